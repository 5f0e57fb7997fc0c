#include "runtime/util/keep_up_report.h"

#include <algorithm>
#include <cstdio>
#include <utility>

namespace hmpc {

KeepUpReport::KeepUpReport(double window_s, double share, std::string what, std::string unit)
    : window_s_(window_s), share_(share), what_(std::move(what)), unit_(std::move(unit)) {}

bool KeepUpReport::Sample(double time, bool behind, double figure, std::string* line) {
  if (window_start_ < 0) window_start_ = time;
  bool report = false;
  if (time >= window_start_ + window_s_) {
    if (samples_ > 0 && behind_ > share_ * samples_) {
      char text[320];
      std::snprintf(text, sizeof(text),
                    "the planner is not keeping up: %.0f %% %s in the last %.0f s (worst %.0f %s); this "
                    "machine plans slower than the behavior needs on the wall clock (--lockstep runs the planner on "
                    "a virtual clock, as the scenarios are tuned)",
                    100.0 * behind_ / samples_, what_.c_str(), time - window_start_, worst_, unit_.c_str());
      *line = text;
      windows_behind_++;
      report = true;
    }
    window_start_ = time;
    samples_ = behind_ = 0;
    worst_ = 0;
  }
  samples_++;
  behind_ += behind;
  if (behind) worst_ = std::max(worst_, figure);
  return report;
}

}  // namespace hmpc
