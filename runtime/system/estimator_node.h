// The state estimator as a node of the LCM system: turns the robot's sensor messages (HMPC_SENSORS) into the
// state the planner and the controller use (HMPC_STATE), once the accelerometer's bias is calibrated, and says
// how the estimate stands (HMPC_ESTIMATOR, a heartbeat, a line per fault). `hmpc estimate` runs it alone;
// `hmpc control --estimate` runs it inside the controller, which answers the estimate without an LCM hop.
#pragma once

#include <mujoco/mujoco.h>

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "hmpc/lcmt_estimator_status.hpp"
#include "hmpc/lcmt_heartbeat.hpp"
#include "hmpc/lcmt_robot_state.hpp"
#include "hmpc/lcmt_sensors.hpp"
#include "runtime/estimation/state_estimator.h"
#include "runtime/model/state.h"

namespace hmpc {

class EstimatorNode {
 public:
  /// `m` and `lcm` must outlive the node. Its lines begin with "hmpc estimate:", wherever it runs.
  EstimatorNode(const mjModel* m, const SensorSpec& sensors, const EstimatorOptions& options, lcm::LCM* lcm);

  bool ok() const { return estimator_.ok(); }
  const std::string& why() const { return estimator_.why(); }

  /// Takes one sensor message: decodes it (a malformed one or another robot's is refused, said and counted),
  /// updates the estimator, reports a new fault. True when it gives a state (calibrated, the reading taken):
  /// state() then holds it, and PublishState() sends it; else the status and heartbeat went out when due.
  bool Take(const lcm::ReceiveBuffer* rbuf);
  /// The state of the last Take() that returned true, and the sensor message's sequence it answers.
  const State& state() const { return state_; }
  int64_t sequence() const { return msg_.sequence; }
  /// Sends state() on HMPC_STATE, under the sensor message's sequence, then the status and heartbeat when due
  /// (after the state: they are not on its way to a control).
  void PublishState();

  /// From the process's main loop: sensors silent for `bound_us` after the first reading are said once (the
  /// node then publishes no state: the controller gets none, and the robot's own timeout takes over).
  void CheckSilence(int64_t bound_us);
  /// The counts of the whole run, one line.
  void Summary() const;

 private:
  void MaybeStatus();
  void PublishStatus();
  // Faults are reported, at most twenty lines a second of robot time (the last reading taken), and counted
  // always.
  void Report(const std::string& line);

  const mjModel* model_;
  lcm::LCM* lcm_;
  StateEstimator estimator_;
  const int feet_;
  const double calibration_seconds_;
  SensorReading reading_;
  State state_;
  lcmt_sensors msg_{};                    // generated LCM types leave members unset
  lcmt_robot_state state_msg_{};          // generated LCM types leave members unset
  lcmt_estimator_status status_msg_{};    // generated LCM types leave members unset
  lcmt_heartbeat heartbeat_{};            // generated LCM types leave members unset
  std::vector<double> update_us_;
  const char* last_fault_ = "";
  double last_fault_time_ = -1, next_status_ = -1e300, next_heartbeat_ = -1e300, report_window_ = -1e300;
  int reports_in_window_ = 0;
  bool announced_calibration_ = false;
  std::atomic<int64_t> last_arrival_us_{0};  // wall clock, written by the LCM thread, read by the main loop
  std::atomic<bool> silent_reported_{false};
  long malformed_ = 0, published_ = 0, not_confident_ = 0;
};

}  // namespace hmpc
