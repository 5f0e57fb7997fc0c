// What hmpc control says about its mode: a fallback that lasts is announced, short flips are folded.
#pragma once

#include <array>
#include <string>

#include "runtime/control/policy_controller.h"

namespace hmpc {

/// Turns the controller's tick-by-tick mode into a few lines a person can read on a loaded machine.
///
/// - A fallback is announced once it has lasted `hold_s` of robot time (the stale bound: shorter ones are
///   what a planner a little late gives), with when it began; its end is announced with its length.
/// - A fallback that ends before `hold_s` is a short flip. The first one after a quiet window is printed at
///   once; those that follow within `window_s` are counted per reason and printed as one line when the window
///   closes. So short flips cost at most two lines per window, and none is lost from the count.
/// - A change of reason within a fallback begins a new fallback.
///
/// Reasons are static strings (ControlTick::reason). No allocation after construction except the returned
/// lines, which are made only when something is said.
class ModeChangeLog {
 public:
  ModeChangeLog(double hold_s, double window_s);

  /// One control tick at robot time `time`. Returns how many lines (0-2) it wrote to `lines`.
  int Tick(double time, ControlMode mode, const char* reason, std::array<std::string, 2>* lines);

  /// At the end of the run: the folded short flips not yet said, if any. True when `line` holds them.
  bool Flush(std::string* line);

  long fallbacks() const { return fallbacks_; }       ///< fallbacks begun (long and short)
  long short_fallbacks() const { return short_; }     ///< of which ended within hold_s

 private:
  struct ReasonCount {
    const char* reason = nullptr;
    long count = 0;
  };
  void EndFallback(double time, std::array<std::string, 2>* lines, int* n);
  bool CloseWindow(double time, std::string* line);

  const double hold_s_, window_s_;
  bool in_fallback_ = false, announced_ = false;
  const char* reason_ = "";
  double since_ = 0, last_time_ = 0;
  // The window of folded short flips: open from the one printed at once until window_s later.
  bool window_open_ = false;
  double window_start_ = 0;
  std::array<ReasonCount, 4> folded_{};
  long folded_total_ = 0, folded_other_ = 0;
  double folded_longest_ = 0;
  long fallbacks_ = 0, short_ = 0;
};

}  // namespace hmpc
