// The robot's state as the planner and the controller get it on a robot: its sensors, then the estimator.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "runtime/estimation/state_estimator.h"
#include "runtime/model/state.h"
#include "runtime/sim/robot_sensors.h"
#include "runtime/sim/simulated_robot.h"

namespace hmpc {

/// How a run senses and estimates the robot's state (ClosedLoopOptions::estimation).
struct EstimationSetup {
  SensorSpec sensors;          ///< the robot description's `sensors:`
  EstimatorOptions estimator;
  unsigned seed = 1;           ///< draws the sensors' bias, noise and spikes
  /// The planner and the controller keep the true state; the estimator runs beside it on the same readings and
  /// is measured against it. The robot's path then does not depend on the estimator, so estimators can be
  /// compared on one stream of readings.
  bool shadow = false;
};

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
  double horizontal_max = 0;
  double drift_per_10s = 0;         ///< horizontal_final per 10 s of the run
  double orientation_max = 0;       ///< root orientation error, rad
  long not_confident = 0;           ///< readings after the calibration whose estimate was not confident
  /// The largest root velocity error of an estimate marked confident, m/s: how honest the confidence is.
  double confident_velocity_max = 0;
  /// One StateEstimator::Update on the wall clock, over the run's first kTimedUpdates readings, us.
  double update_median_us = 0, update_p99_us = 0, update_max_us = 0;
  EstimateStatus status;            ///< the estimator's own counts at the end
};

/// Reads the simulated robot's sensors and estimates its state from them, measuring the estimate against
/// the simulator's truth (for the report only: nothing else sees the truth).
class EstimatedState {
 public:
  /// False from ok() with why() when the sensor spec does not fit the robot's model.
  EstimatedState(const SimulatedRobot& robot, const EstimationSetup& setup);

  bool ok() const { return sensors_.ok() && estimator_.ok(); }
  bool shadow() const { return shadow_; }
  std::string why() const { return !sensors_.ok() ? sensors_.why() : estimator_.why(); }

  /// The harness: holds the robot still where it starts (no velocity, no acceleration) for the estimator's
  /// calibration time, before robot time 0 of the run. The simulation is not advanced.
  void Calibrate(const SimulatedRobot& robot);

  /// One reading of the sensors after the robot's last step, and the estimate from it into `state` (act and
  /// mocap from the robot: they are not the robot's to sense). No allocation after the first call.
  void Read(const SimulatedRobot& robot, State* state);

  EstimationReport report() const;
  const EstimateStatus& status() const { return estimator_.status(); }
  /// The bias the sensors drew (the truth the calibration is measured against).
  const double* true_accel_bias() const { return sensors_.accel_bias(); }

 private:
  RobotSensors sensors_;
  StateEstimator estimator_;
  SensorReading reading_;
  UniqueData held_;  // the harness's copy of the robot's data
  const double calibration_seconds_;
  const bool shadow_;
  bool read_once_ = false;
  double start_x_ = 0, start_y_ = 0, start_time_ = 0;
  double velocity_sq_ = 0, angular_sq_ = 0, height_sq_ = 0;
  EstimationReport report_;
  static constexpr size_t kTimedUpdates = 600000;  // ten minutes of readings
  std::vector<double> update_us_;
};

}  // namespace hmpc
