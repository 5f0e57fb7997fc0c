// The robot's state as the planner and the controller get it on a robot: its sensors, then the estimator.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "runtime/estimation/contact_slide_meter.h"
#include "runtime/estimation/estimation_report.h"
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
  /// The estimate of the last reading (what the planner and the controller last got); no allocation.
  void LastEstimate(State* state) const { estimator_.Estimate(state); }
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
  double start_x_ = 0, start_y_ = 0;
  EstimationReport report_;
  EstimateErrorMeter meter_;
  ContactSlideMeter slide_;
  static constexpr size_t kTimedUpdates = 600000;  // ten minutes of readings
  std::vector<double> update_us_;
};

}  // namespace hmpc
