#include "runtime/system/estimator_node.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "runtime/lcm/sensor_message.h"
#include "runtime/lcm/state_message.h"
#include "runtime/system/lcm_transport.h"
#include "runtime/util/statistics.h"

namespace hmpc {

EstimatorNode::EstimatorNode(const mjModel* m, const SensorSpec& sensors, const EstimatorOptions& options,
                             lcm::LCM* lcm)
    : model_(m), lcm_(lcm), estimator_(m, sensors, options), feet_(static_cast<int>(sensors.feet.size())),
      calibration_seconds_(options.calibration_seconds) {
  state_.Allocate(m);
  heartbeat_.process = "estimate";
  heartbeat_.pid = static_cast<int32_t>(getpid());
  update_us_.reserve(1 << 16);
}

bool EstimatorNode::Take(const lcm::ReceiveBuffer* rbuf) {
  const int64_t now = NowMicros();
  const int64_t silent_us = now - last_arrival_us_.exchange(now);
  if (silent_reported_.exchange(false)) {
    std::printf("hmpc estimate: sensor readings again after %.0f ms of silence\n", silent_us / 1000.0);
    std::fflush(stdout);
  }
  if (!Decode(rbuf, &msg_)) {
    malformed_++;
    Report("refused a malformed sensor message (it does not decode)");
    return false;
  }
  std::string why;
  if (!SensorReadingFromMessage(msg_, model_->nq - 7, model_->nv - 6, feet_, &reading_, &why)) {
    malformed_++;
    Report("refused: " + why);
    return false;
  }
  const auto start = std::chrono::steady_clock::now();
  const bool taken = estimator_.Update(reading_);
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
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
    // Said on the bus at once too: the harness stops the robot's clock on this news.
    next_status_ = next_heartbeat_ = -1e300;
  }
  if (!taken || !status.calibrated) {
    MaybeStatus();
    return false;
  }
  estimator_.Estimate(&state_);
  published_++;
  not_confident_ += !status.confident;
  return true;
}

void EstimatorNode::PublishState() {
  FillStateMessage(state_, msg_.sequence, NowMicros(), &state_msg_);
  lcm_->publish(kStateChannel, &state_msg_);
  MaybeStatus();
}

void EstimatorNode::CheckSilence(int64_t bound_us) {
  const int64_t last = last_arrival_us_.load();
  if (last == 0 || NowMicros() - last < bound_us || silent_reported_.exchange(true)) return;
  std::printf("hmpc estimate: no sensor reading for %.0f ms: the robot's sensors are silent, no state is published\n",
              bound_us / 1000.0);
  std::fflush(stdout);
}

void EstimatorNode::Summary() const {
  const EstimateStatus& s = estimator_.status();
  std::printf("hmpc estimate: %ld readings, %ld states published (%ld not confident); %ld readings refused, %ld "
              "malformed messages, %ld spikes removed, %ld updates with a slipping contact, %ld stale gaps, %ld "
              "calibration restarts; update median %.1f us p99 %.1f us\n",
              s.readings, published_, not_confident_, s.refused_readings, malformed_, s.outliers, s.slips,
              s.stale_gaps, s.calibration_restarts, Median(update_us_), Quantile(update_us_, 0.99));
}

void EstimatorNode::MaybeStatus() {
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

void EstimatorNode::PublishStatus() {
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

void EstimatorNode::Report(const std::string& line) {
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

}  // namespace hmpc
