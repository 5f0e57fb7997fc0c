// Whether the planner keeps up on the wall clock, said once per window instead of once per event.
#pragma once

#include <string>

namespace hmpc {

/// Counts samples (a control tick in fallback or not; a progress report's policy lag over its bound or not)
/// over windows of `window_s` of robot time. At the end of a window in which more than `share` of the samples
/// were behind, Sample returns true once, with a line naming the share, the worst figure seen and the hint.
/// No allocation after construction except the returned line, so the 1 kHz thread may call it.
class KeepUpReport {
 public:
  /// `what` says what a behind sample is ("in fallback"), `unit` the figure's unit ("ms of policy age").
  KeepUpReport(double window_s, double share, std::string what, std::string unit);

  /// One sample at robot time `time`; `figure` is what it measured (the policy's age, its lag). True when a
  /// window closed behind: `line` then holds the report.
  bool Sample(double time, bool behind, double figure, std::string* line);

  long windows_behind() const { return windows_behind_; }

 private:
  const double window_s_, share_;
  const std::string what_, unit_;
  double window_start_ = -1;
  long samples_ = 0, behind_ = 0, windows_behind_ = 0;
  double worst_ = 0;
};

}  // namespace hmpc
