#include "runtime/control/mode_change_log.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace hmpc {

ModeChangeLog::ModeChangeLog(double hold_s, double window_s) : hold_s_(hold_s), window_s_(window_s) {}

int ModeChangeLog::Tick(double time, ControlMode mode, const char* reason, std::array<std::string, 2>* lines) {
  int n = 0;
  char text[320];
  last_time_ = time;
  // A new simulation restarts robot time: what was open belongs to the old one.
  if (in_fallback_ && time < since_) in_fallback_ = false;
  if (window_open_ && time < window_start_) window_open_ = false;
  if (window_open_ && time >= window_start_ + window_s_ - 1e-9 && CloseWindow(time, &(*lines)[n])) n++;

  const bool fallback = mode == ControlMode::kFallback;
  if (in_fallback_ && (!fallback || std::strcmp(reason, reason_) != 0)) EndFallback(time, lines, &n);
  if (fallback && !in_fallback_) {
    in_fallback_ = true;
    announced_ = false;
    reason_ = reason;
    since_ = time;
    fallbacks_++;
  }
  if (in_fallback_ && !announced_ && time - since_ >= hold_s_ - 1e-9 && n < 2) {
    std::snprintf(text, sizeof(text), "t=%.3f s  FALLBACK -- %s (since t=%.3f s)", time, reason_, since_);
    (*lines)[n++] = text;
    announced_ = true;
  }
  return n;
}

void ModeChangeLog::EndFallback(double time, std::array<std::string, 2>* lines, int* n) {
  char text[320];
  const double length_ms = (time - since_) * 1000;
  in_fallback_ = false;
  if (announced_) {
    std::snprintf(text, sizeof(text), "t=%.3f s  following the policy (after %.0f ms in fallback)", time, length_ms);
    if (*n < 2) (*lines)[(*n)++] = text;
    return;
  }
  short_++;
  if (!window_open_) {
    window_open_ = true;
    window_start_ = time;
    std::snprintf(text, sizeof(text), "t=%.3f s  short fallback (%.0f ms, under the %.0f ms bound) -- %s", time,
                  length_ms, hold_s_ * 1000, reason_);
    if (*n < 2) (*lines)[(*n)++] = text;
    return;
  }
  folded_total_++;
  folded_longest_ = std::max(folded_longest_, length_ms);
  for (ReasonCount& slot : folded_) {
    if (slot.reason == nullptr) slot.reason = reason_;
    if (std::strcmp(slot.reason, reason_) == 0) {
      slot.count++;
      return;
    }
  }
  folded_other_++;
}

bool ModeChangeLog::CloseWindow(double time, std::string* line) {
  window_open_ = false;
  if (folded_total_ == 0) return false;
  char text[640];
  int used = std::snprintf(text, sizeof(text), "t=%.3f s  %ld more short fallback%s in the last %.1f s (longest %.0f ms):",
                           time, folded_total_, folded_total_ == 1 ? "" : "s", time - window_start_, folded_longest_);
  for (ReasonCount& slot : folded_) {
    if (slot.reason != nullptr && used < static_cast<int>(sizeof(text))) {
      used += std::snprintf(text + used, sizeof(text) - used, "%s %ld x %s", &slot != &folded_[0] ? "," : "",
                            slot.count, slot.reason);
    }
    slot = ReasonCount();
  }
  if (folded_other_ > 0 && used < static_cast<int>(sizeof(text))) {
    std::snprintf(text + used, sizeof(text) - used, ", %ld for other reasons", folded_other_);
  }
  folded_total_ = folded_other_ = 0;
  folded_longest_ = 0;
  *line = text;
  return true;
}

bool ModeChangeLog::Flush(std::string* line) { return window_open_ && CloseWindow(last_time_, line); }

}  // namespace hmpc
