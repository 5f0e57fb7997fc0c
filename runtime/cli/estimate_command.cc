// `hmpc estimate`: the state estimator of the LCM system (the seed's section II-A). Turns the robot's sensor
// readings (HMPC_SENSORS) into the state the planner and the controller use (HMPC_STATE), once the
// accelerometer's bias is calibrated, and says how the estimate stands (HMPC_ESTIMATOR).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "hmpc/lcmt_estimator_status.hpp"
#include "hmpc/lcmt_heartbeat.hpp"
#include "hmpc/lcmt_robot_state.hpp"
#include "hmpc/lcmt_sensors.hpp"
#include "runtime/cli/commands.h"
#include "runtime/cli/process_model.h"
#include "runtime/cli/robot_catalog.h"
#include "runtime/cli/usage_error.h"
#include "runtime/estimation/state_estimator.h"
#include "runtime/lcm/sensor_message.h"
#include "runtime/lcm/state_message.h"
#include "runtime/model/model_search_path.h"
#include "runtime/model/robot_models.h"
#include "runtime/system/lcm_process.h"
#include "runtime/system/lcm_transport.h"
#include "runtime/util/statistics.h"

namespace hmpc {
namespace {

using Clock = std::chrono::steady_clock;

class EstimateProcess {
 public:
  EstimateProcess(const mjModel* m, const SensorSpec& sensors, const EstimatorOptions& options, lcm::LCM* lcm)
      : model_(m), lcm_(lcm), estimator_(m, sensors, options), feet_(static_cast<int>(sensors.feet.size())),
        calibration_seconds_(options.calibration_seconds) {
    state_.Allocate(m);
    heartbeat_.process = "estimate";
    heartbeat_.pid = static_cast<int32_t>(getpid());
    update_us_.reserve(1 << 16);
  }

  bool ok() const { return estimator_.ok(); }
  const std::string& why() const { return estimator_.why(); }

  void OnSensors(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    const int64_t now = NowMicros();
    const int64_t silent_us = now - last_arrival_us_.exchange(now);
    if (silent_reported_.exchange(false)) {
      std::printf("hmpc estimate: sensor readings again after %.0f ms of silence\n", silent_us / 1000.0);
      std::fflush(stdout);
    }
    if (!Decode(rbuf, &msg_)) {
      malformed_++;
      Report("refused a malformed sensor message (it does not decode)");
      return;
    }
    std::string why;
    if (!SensorReadingFromMessage(msg_, model_->nq - 7, model_->nv - 6, feet_, &reading_, &why)) {
      malformed_++;
      Report("refused: " + why);
      return;
    }
    const auto start = Clock::now();
    const bool taken = estimator_.Update(reading_);
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - start).count();
    if (update_us_.size() < update_us_.capacity()) update_us_.push_back(us);
    const EstimateStatus& status = estimator_.status();
    if (status.fault_time != last_fault_time_ || status.fault != last_fault_) {
      last_fault_ = status.fault;
      last_fault_time_ = status.fault_time;
      Report(std::string(status.fault));
      PublishStatus();
    }
    if (status.calibrated && !announced_calibration_) {
      announced_calibration_ = true;
      std::printf("hmpc estimate: t=%.3f s  calibrated: accelerometer bias (%.3f, %.3f, %.3f) m/s^2 over %.2f s still%s; "
                  "publishing the state\n", estimator_.time(), status.accel_bias[0], status.accel_bias[1],
                  status.accel_bias[2], calibration_seconds_, msg_.held ? " in the harness" : "");
      std::fflush(stdout);
    }
    if (!taken || !status.calibrated) {
      MaybeStatus();
      return;
    }
    estimator_.Estimate(&state_);
    FillStateMessage(state_, msg_.sequence, NowMicros(), &state_msg_);
    lcm_->publish(kStateChannel, &state_msg_);
    published_++;
    not_confident_ += !status.confident;
    MaybeStatus();
  }

  // From the process's main loop: sensors silent for `bound_us` after the first reading are said once (the
  // estimator then publishes no state: the controller gets none, and the robot's own timeout takes over).
  void CheckSilence(int64_t bound_us) {
    const int64_t last = last_arrival_us_.load();
    if (last == 0 || NowMicros() - last < bound_us || silent_reported_.exchange(true)) return;
    std::printf("hmpc estimate: no sensor reading for %.0f ms: the robot's sensors are silent, no state is published\n",
                bound_us / 1000.0);
    std::fflush(stdout);
  }

  void Summary() const {
    const EstimateStatus& s = estimator_.status();
    std::printf("hmpc estimate: %ld readings, %ld states published (%ld not confident); %ld readings refused, %ld "
                "malformed messages, %ld spikes removed, %ld updates with a slipping contact, %ld stale gaps, %ld "
                "calibration restarts; update median %.1f us p99 %.1f us\n",
                s.readings, published_, not_confident_, s.refused_readings, malformed_, s.outliers, s.slips,
                s.stale_gaps, s.calibration_restarts, Median(update_us_), Quantile(update_us_, 0.99));
  }

 private:
  void MaybeStatus() {
    const double time = estimator_.time();
    if (time >= next_status_) PublishStatus();
    if (time >= next_heartbeat_) {
      next_heartbeat_ = time + 1;
      const EstimateStatus& s = estimator_.status();
      char text[200];
      std::snprintf(text, sizeof(text), "%s, velocity spread %.3f m/s, %d contacts, %ld refused, %ld slips",
                    !s.calibrated ? "calibrating" : s.confident ? "confident" : "NOT CONFIDENT",
                    std::max({s.velocity_std[0], s.velocity_std[1], s.velocity_std[2]}), s.contacts,
                    s.refused_readings, s.slips);
      heartbeat_.utime = NowMicros();
      heartbeat_.sequence++;
      heartbeat_.status = text;
      lcm_->publish(kHeartbeatChannel, &heartbeat_);
    }
  }

  void PublishStatus() {
    next_status_ = estimator_.time() + 0.1;
    const EstimateStatus& s = estimator_.status();
    status_msg_.utime = NowMicros();
    status_msg_.time = estimator_.time();
    status_msg_.calibrated = s.calibrated;
    status_msg_.confident = s.confident;
    status_msg_.calibration_progress = s.calibration_progress;
    status_msg_.vector_size = 3;
    status_msg_.position_std.assign(s.position_std, s.position_std + 3);
    status_msg_.velocity_std.assign(s.velocity_std, s.velocity_std + 3);
    status_msg_.accel_bias.assign(s.accel_bias, s.accel_bias + 3);
    status_msg_.contacts = s.contacts;
    status_msg_.readings = s.readings;
    status_msg_.refused_readings = s.refused_readings;
    status_msg_.spikes = s.outliers;
    status_msg_.slips = s.slips;
    status_msg_.stale_gaps = s.stale_gaps;
    status_msg_.calibration_restarts = s.calibration_restarts;
    status_msg_.fault = s.fault;
    status_msg_.fault_time = s.fault_time;
    lcm_->publish(kEstimatorChannel, &status_msg_);
  }

  // Faults are reported, at most twenty lines a second of robot time (the last reading taken), and counted
  // always.
  void Report(const std::string& line) {
    if (line.empty()) return;
    const double time = estimator_.time();
    if (time >= report_window_ + 1 || time < report_window_) {
      report_window_ = time;
      reports_in_window_ = 0;
    }
    if (reports_in_window_++ < 20) {
      std::printf("hmpc estimate: t=%.3f s  %s\n", time, line.c_str());
      std::fflush(stdout);
    }
  }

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

}  // namespace

int RunEstimate(const std::vector<std::string>& args, lcm::LCM* shared, const StopToken& stop) {
  ArgumentCursor cursor(args, "estimate");
  std::string url, model_file = kDefaultRobotModel;
  EstimatorOptions options;
  // Sensors silent this long are said (a robot in lockstep waits for its planner: hmpc up gives it longer).
  double silence_ms = 100;
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (a == "--url") {
      url = cursor.Value(a);
    } else if (a == "--model") {
      model_file = cursor.Value(a);
    } else if (a == "--calibration-seconds") {
      options.calibration_seconds = cursor.Number(a, 0.01, 60);
    } else if (a == "--silence-ms") {
      silence_ms = cursor.Number(a, 10, 60000);
    } else {
      cursor.Unknown(a, {"--url", "--model", "--calibration-seconds", "--silence-ms"});
    }
  }
  std::string path, error;
  UniqueModel model = LoadProcessModel("estimate", model_file, &path);
  if (!model) return 1;
  // The sensors the robot's description declares (the seed's set by default).
  const RobotDescription* robot = FindRobotDescription(model_file);
  const SensorSpec sensors = robot != nullptr ? robot->sensors : SensorSpec();
  std::unique_ptr<LcmEndpoint> endpoint = LcmEndpoint::Open(shared, url, &error);
  if (!endpoint) {
    std::fprintf(stderr, "hmpc estimate: error: %s\n", error.c_str());
    return 1;
  }
  {
    EstimateProcess process(model.get(), sensors, options, &endpoint->lcm());
    if (!process.ok()) {
      std::fprintf(stderr, "hmpc estimate: error: %s\n", process.why().c_str());
      return 1;
    }
    endpoint->Subscribe(kSensorsChannel, &EstimateProcess::OnSensors, &process);
    endpoint->StartHandling();
    std::printf("hmpc estimate: %s, IMU on %s, %zu foot force sensors; calibrates the accelerometer's bias over "
                "%.2f s still, then publishes the state\n", path.c_str(), sensors.imu_body.c_str(),
                sensors.feet.size(), options.calibration_seconds);
    std::fflush(stdout);
    while (!stop.stop_requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      process.CheckSilence(static_cast<int64_t>(silence_ms * 1000));
    }
    endpoint.reset();  // no handler runs after this
    process.Summary();
  }
  return 0;
}

int EstimateCommand(const std::vector<std::string>& args) { return RunEstimate(args, nullptr, StopToken()); }

}  // namespace hmpc
