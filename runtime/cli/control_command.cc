// `hmpc control`: the 1 kHz controller. Answers every robot state with a control: the newest good policy
// evaluated on it, or, without a fresh good policy, the fallback that holds the posture with damping. With
// --estimate it runs the state estimator itself: it answers the robot's sensor readings on the estimate at
// once, then publishes that estimate for the planner (one LCM hop fewer between a reading and its control).
#include <array>
#include <chrono>
#include <memory>
#include <cstdio>
#include <thread>
#include <string>
#include <vector>

#include <unistd.h>

#include "hmpc/lcmt_control.hpp"
#include "hmpc/lcmt_heartbeat.hpp"
#include "hmpc/lcmt_policy.hpp"
#include "hmpc/lcmt_robot_state.hpp"
#include "runtime/cli/commands.h"
#include "runtime/cli/estimator_flags.h"
#include "runtime/cli/process_model.h"
#include "runtime/cli/usage_error.h"
#include "runtime/control/policy_controller.h"
#include "runtime/lcm/state_message.h"
#include "runtime/control/mode_change_log.h"
#include "runtime/model/model_search_path.h"
#include "runtime/model/robot_models.h"
#include "runtime/system/estimator_node.h"
#include "runtime/system/lcm_process.h"
#include "runtime/system/lcm_transport.h"
#include "runtime/util/keep_up_report.h"
#include "runtime/util/statistics.h"

namespace hmpc {
namespace {

class ControlProcess {
 public:
  /// `estimator`: null, or the estimator whose states this process answers (OnSensors).
  ControlProcess(const mjModel* m, lcm::LCM* lcm, const ControllerOptions& options, EstimatorNode* estimator)
      : model_(m), lcm_(lcm), controller_(m, options), estimator_(estimator), ctrl_(m->nu, 0.0),
        mode_log_(options.max_policy_age, 3) {
    state_.Allocate(m);
    control_.nu = m->nu;
    control_.ctrl.assign(m->nu, 0.0);
    heartbeat_.process = "control";
    heartbeat_.pid = static_cast<int32_t>(getpid());
  }

  void OnPolicy(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    if (!Decode(rbuf, &policy_)) {
      Report("refused a malformed policy message (it does not decode)");
      malformed_++;
      return;
    }
    std::string why;
    if (!controller_.OfferPolicy(policy_, &why)) Report("refused policy: " + why);
  }

  void OnState(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    if (!Decode(rbuf, &state_msg_)) {
      malformed_++;
      Report("refused a malformed state message (it does not decode)");
      return;
    }
    std::string why;
    if (!StateFromMessage(state_msg_, model_, &state_, &why)) {
      refused_states_++;
      Report("refused state: " + why);
      return;
    }
    Answer(state_, state_msg_.sequence);
  }

  // A sensor reading: the control on its estimate goes out first, the estimate for the planner after it.
  void OnSensors(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    if (!estimator_->Take(rbuf)) return;
    Answer(estimator_->state(), estimator_->sequence());
    estimator_->PublishState();
  }

  void Summary() {
    std::string folded;
    if (mode_log_.Flush(&folded)) std::printf("hmpc control: %s\n", folded.c_str());
    std::printf("hmpc control: %ld controls, %ld in fallback; policies %lu accepted, %lu refused; %ld malformed "
                "messages, %ld refused states\n",
                ticks_, fallback_ticks_, static_cast<unsigned long>(controller_.accepted()),
                static_cast<unsigned long>(controller_.rejected()), malformed_, refused_states_);
  }

 private:
  void Answer(const State& state, int64_t sequence) {
    time_ = state.time;
    const ControlTick tick = controller_.Compute(state, ctrl_.data());
    control_.utime = NowMicros();
    control_.state_time = state.time;
    control_.state_sequence = sequence;
    control_.policy_sequence = tick.mode == ControlMode::kPolicy ? static_cast<int64_t>(tick.policy_sequence) : -1;
    control_.mode = tick.mode == ControlMode::kPolicy ? lcmt_control::MODE_POLICY : lcmt_control::MODE_FALLBACK;
    std::copy(ctrl_.begin(), ctrl_.end(), control_.ctrl.begin());
    lcm_->publish(kControlChannel, &control_);
    ticks_++;
    fallback_ticks_ += tick.mode == ControlMode::kFallback;
    const int said = mode_log_.Tick(state.time, tick.mode, tick.reason, &mode_lines_);
    for (int i = 0; i < said; i++) std::printf("hmpc control: %s\n", mode_lines_[i].c_str());
    if (said > 0) std::fflush(stdout);
    last_mode_ = tick.mode;
    // Before the first policy the fallback is the plan (the robot waits for the planner's warm-up).
    std::string behind;
    if (controller_.accepted() > 0 &&
        keep_up_.Sample(state.time, tick.mode == ControlMode::kFallback, tick.policy_age * 1000, &behind)) {
      std::printf("hmpc control: t=%.3f s  %s\n", state.time, behind.c_str());
      std::fflush(stdout);
    }
    if (state.time >= next_heartbeat_) {
      next_heartbeat_ = state.time + 1;
      char status[160];
      std::snprintf(status, sizeof(status), "%s, %lu policies accepted, %lu refused, %ld of %ld ticks in fallback",
                    last_mode_ == ControlMode::kPolicy ? "policy" : "fallback",
                    static_cast<unsigned long>(controller_.accepted()), static_cast<unsigned long>(controller_.rejected()),
                    fallback_ticks_, ticks_);
      heartbeat_.utime = NowMicros();
      heartbeat_.sequence++;
      heartbeat_.status = status;
      lcm_->publish(kHeartbeatChannel, &heartbeat_);
    }
  }

  // Rejections are reported, at most fifty lines a second of robot time, and counted always.
  void Report(const std::string& line) {
    if (time_ >= report_window_ + 1) {
      report_window_ = time_;
      reports_in_window_ = 0;
    }
    if (reports_in_window_++ < 50) {
      std::printf("hmpc control: t=%.3f s  %s\n", time_, line.c_str());
      std::fflush(stdout);
    }
  }

  const mjModel* model_;
  lcm::LCM* lcm_;
  PolicyController controller_;
  EstimatorNode* const estimator_;
  State state_;
  lcmt_robot_state state_msg_{};  // generated LCM types leave members unset
  lcmt_policy policy_{};  // generated LCM types leave members unset
  lcmt_control control_{};  // generated LCM types leave members unset
  lcmt_heartbeat heartbeat_{};  // generated LCM types leave members unset
  std::vector<double> ctrl_;
  ControlMode last_mode_ = ControlMode::kPolicy;
  // A fallback shorter than the stale bound is a late policy, not news: folded, as ModeChangeLog says.
  ModeChangeLog mode_log_;
  std::array<std::string, 2> mode_lines_;
  long ticks_ = 0, fallback_ticks_ = 0, malformed_ = 0, refused_states_ = 0;
  double next_heartbeat_ = 0, report_window_ = -1e9;
  double time_ = 0;  // the robot time of the last state answered
  int reports_in_window_ = 0;
  // Behind: more than a quarter of a 3 s window's ticks (robot time) on the fallback law.
  KeepUpReport keep_up_{3, 0.25, "of the control ticks in fallback", "ms of policy age"};
};

}  // namespace

int RunControl(const std::vector<std::string>& args, lcm::LCM* shared, const StopToken& stop) {
  ArgumentCursor cursor(args, "control");
  std::string url, model_file = kDefaultRobotModel;
  ControllerOptions options;
  bool estimate = false;
  EstimatorFlagValues estimator_flags;
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (a == "--url") {
      url = cursor.Value(a);
    } else if (a == "--model") {
      model_file = cursor.Value(a);
    } else if (a == "--max-policy-age") {
      options.max_policy_age = cursor.Number(a, 0.001, 10);
    } else if (a == "--estimate") {
      estimate = true;
    } else if (estimator_flags.Parse(a, cursor)) {
      continue;
    } else {
      std::vector<std::string> valid = {"--url", "--model", "--max-policy-age", "--estimate"};
      const std::vector<std::string> estimator = EstimatorFlags();
      valid.insert(valid.end(), estimator.begin(), estimator.end());
      cursor.Unknown(a, valid);
    }
  }
  std::string path, error;
  UniqueModel model = LoadProcessModel("control", model_file, &path);
  if (!model) return 1;
  std::unique_ptr<LcmEndpoint> endpoint = LcmEndpoint::Open(shared, url, &error);
  if (!endpoint) {
    std::fprintf(stderr, "hmpc control: error: %s\n", error.c_str());
    return 1;
  }
  {
    const SensorSpec sensors = SensorsOfRobot(model_file);
    std::unique_ptr<EstimatorNode> estimator;
    if (estimate) {
      estimator = std::make_unique<EstimatorNode>(model.get(), sensors, estimator_flags.options, &endpoint->lcm());
      if (!estimator->ok()) {
        std::fprintf(stderr, "hmpc control: error: %s\n", estimator->why().c_str());
        return 1;
      }
    }
    ControlProcess process(model.get(), &endpoint->lcm(), options, estimator.get());
    endpoint->Subscribe(kPolicyChannel, &ControlProcess::OnPolicy, &process);
    // With the estimator here, the states on the bus are this process's own: it answers the readings instead.
    if (estimator) {
      endpoint->Subscribe(kSensorsChannel, &ControlProcess::OnSensors, &process);
    } else {
      endpoint->Subscribe(kStateChannel, &ControlProcess::OnState, &process);
    }
    endpoint->StartHandling();
    std::printf("hmpc control: %s; a policy older than %.0f ms falls back to its final knot's law\n", path.c_str(),
                1000 * options.max_policy_age);
    if (estimator) {
      std::printf("hmpc control: the state estimator runs here: IMU on %s, %zu foot force sensors; it calibrates the "
                  "accelerometer's bias over %.2f s still, then each reading is answered on its estimate, which goes "
                  "to the planner after the control\n",
                  sensors.imu_body.c_str(), sensors.feet.size(), estimator_flags.options.calibration_seconds);
    }
    std::fflush(stdout);
    while (!stop.stop_requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (estimator) estimator->CheckSilence(static_cast<int64_t>(estimator_flags.silence_ms * 1000));
    }
    endpoint.reset();  // no handler runs after this: the process may go
    process.Summary();
    if (estimator) estimator->Summary();
  }
  return 0;
}

int ControlCommand(const std::vector<std::string>& args) { return RunControl(args, nullptr, StopToken()); }

}  // namespace hmpc
