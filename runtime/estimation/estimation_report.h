// How far a run's estimates were from the simulator's truth: measured in process (`hmpc run --estimate`) and
// on a log's readings (`hmpc bench estimate`), printed and written as JSON the same way by both.
#pragma once

#include <string>

#include "runtime/estimation/state_estimator.h"
#include "runtime/util/json_writer.h"

namespace hmpc {

/// How far the estimate was from the truth over a run (after the calibration), and what the estimator met.
struct EstimationReport {
  bool calibrated = false;
  double calibration_seconds = 0;   ///< robot time the harness held the robot still
  long samples = 0;
  double velocity_rms = 0;          ///< root linear velocity error, m/s
  double velocity_max = 0;
  double angular_velocity_rms = 0;  ///< root angular velocity error (its own frame), rad/s
  double height_rms = 0;            ///< root height error, m
  double horizontal_final = 0;      ///< root x-y error at the end, m (the drift)
  double horizontal_error[2] = {0, 0};  ///< that error, estimate less truth, world x and y, m
  double horizontal_max = 0;
  double drift_per_10s = 0;         ///< horizontal_final per 10 s of the run
  double seconds = 0;               ///< robot time from the first estimate measured to the last
  double orientation_max = 0;       ///< root orientation error, rad
  /// ContactSlideMeter: how far the contacts the estimator believed still truly moved over the run
  /// (horizontal, m), and the drift less that slide (the estimator's own part of it, m).
  bool slide_measured = false;
  double contact_slide = 0, drift_less_slide = 0;
  double drift_less_slide_per_10s = 0;  ///< drift_less_slide per 10 s of the run
  long not_confident = 0;           ///< readings after the calibration whose estimate was not confident
  /// The largest root velocity error of an estimate marked confident, m/s: how honest the confidence is.
  double confident_velocity_max = 0;
  /// One StateEstimator::Update on the wall clock, us.
  double update_median_us = 0, update_p99_us = 0, update_max_us = 0;
  EstimateStatus status;            ///< the estimator's own counts at the end
};

/// Accumulates the error figures of EstimationReport, one calibrated estimate beside its truth at a time.
class EstimateErrorMeter {
 public:
  /// `qpos`, `qvel`: the estimate; `true_qpos`, `true_qvel`: the simulator's state at the same robot `time`
  /// (a floating base first, MuJoCo's layout).
  void Add(const double* qpos, const double* qvel, const double* true_qpos, const double* true_qvel, double time,
           bool confident);
  /// Sets the error figures and `samples`, `not_confident`; leaves the rest of `report` as it is.
  void Fill(EstimationReport* report) const;

 private:
  EstimationReport figures_;
  double start_time_ = 0, velocity_sq_ = 0, angular_sq_ = 0, height_sq_ = 0;
};

/// "root velocity error 0.013 m/s RMS (max ...), drift ... ; an update 13.2 us median, ...": the report in one
/// line, as `hmpc run` and `hmpc bench estimate` print it.
std::string DescribeEstimation(const EstimationReport& e);

/// The report as the `estimation` object of `--json`.
JsonObject EstimationJson(const EstimationReport& e);

}  // namespace hmpc
