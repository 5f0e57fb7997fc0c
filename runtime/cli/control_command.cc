// `hmpc control`: the 1 kHz controller. Answers every robot state with a control: the newest good policy
// evaluated on it, or, without a fresh good policy, the fallback that holds the posture with damping.
#include <array>
#include <chrono>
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
#include "runtime/cli/process_model.h"
#include "runtime/cli/usage_error.h"
#include "runtime/control/policy_controller.h"
#include "runtime/lcm/state_message.h"
#include "runtime/control/mode_change_log.h"
#include "runtime/model/model_search_path.h"
#include "runtime/model/robot_models.h"
#include "runtime/system/lcm_process.h"
#include "runtime/system/lcm_transport.h"
#include "runtime/util/keep_up_report.h"
#include "runtime/util/statistics.h"

namespace hmpc {
namespace {

class ControlProcess {
 public:
  ControlProcess(const mjModel* m, lcm::LCM* lcm, const ControllerOptions& options)
      : model_(m), lcm_(lcm), controller_(m, options), ctrl_(m->nu, 0.0), mode_log_(options.max_policy_age, 3) {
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
    const ControlTick tick = controller_.Compute(state_, ctrl_.data());
    control_.utime = NowMicros();
    control_.state_time = state_.time;
    control_.state_sequence = state_msg_.sequence;
    control_.policy_sequence = tick.mode == ControlMode::kPolicy ? static_cast<int64_t>(tick.policy_sequence) : -1;
    control_.mode = tick.mode == ControlMode::kPolicy ? lcmt_control::MODE_POLICY : lcmt_control::MODE_FALLBACK;
    std::copy(ctrl_.begin(), ctrl_.end(), control_.ctrl.begin());
    lcm_->publish(kControlChannel, &control_);
    ticks_++;
    fallback_ticks_ += tick.mode == ControlMode::kFallback;
    const int said = mode_log_.Tick(state_.time, tick.mode, tick.reason, &mode_lines_);
    for (int i = 0; i < said; i++) std::printf("hmpc control: %s\n", mode_lines_[i].c_str());
    if (said > 0) std::fflush(stdout);
    last_mode_ = tick.mode;
    // Before the first policy the fallback is the plan (the robot waits for the planner's warm-up).
    std::string behind;
    if (controller_.accepted() > 0 &&
        keep_up_.Sample(state_.time, tick.mode == ControlMode::kFallback, tick.policy_age * 1000, &behind)) {
      std::printf("hmpc control: t=%.3f s  %s\n", state_.time, behind.c_str());
      std::fflush(stdout);
    }
    if (state_.time >= next_heartbeat_) {
      next_heartbeat_ = state_.time + 1;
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

  void Summary() {
    std::string folded;
    if (mode_log_.Flush(&folded)) std::printf("hmpc control: %s\n", folded.c_str());
    std::printf("hmpc control: %ld controls, %ld in fallback; policies %lu accepted, %lu refused; %ld malformed "
                "messages, %ld refused states\n",
                ticks_, fallback_ticks_, static_cast<unsigned long>(controller_.accepted()),
                static_cast<unsigned long>(controller_.rejected()), malformed_, refused_states_);
  }

 private:
  // Rejections are reported, at most fifty lines a second of robot time, and counted always.
  void Report(const std::string& line) {
    if (state_.time >= report_window_ + 1) {
      report_window_ = state_.time;
      reports_in_window_ = 0;
    }
    if (reports_in_window_++ < 50) {
      std::printf("hmpc control: t=%.3f s  %s\n", state_.time, line.c_str());
      std::fflush(stdout);
    }
  }

  const mjModel* model_;
  lcm::LCM* lcm_;
  PolicyController controller_;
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
  int reports_in_window_ = 0;
  // Behind: more than a quarter of a 3 s window's ticks (robot time) on the fallback law.
  KeepUpReport keep_up_{3, 0.25, "of the control ticks in fallback", "ms of policy age"};
};

}  // namespace

int RunControl(const std::vector<std::string>& args, lcm::LCM* shared, const StopToken& stop) {
  ArgumentCursor cursor(args, "control");
  std::string url, model_file = kDefaultRobotModel;
  ControllerOptions options;
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (a == "--url") {
      url = cursor.Value(a);
    } else if (a == "--model") {
      model_file = cursor.Value(a);
    } else if (a == "--max-policy-age") {
      options.max_policy_age = cursor.Number(a, 0.001, 10);
    } else {
      cursor.Unknown(a, {"--url", "--model", "--max-policy-age"});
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
    ControlProcess process(model.get(), &endpoint->lcm(), options);
    endpoint->Subscribe(kPolicyChannel, &ControlProcess::OnPolicy, &process);
    endpoint->Subscribe(kStateChannel, &ControlProcess::OnState, &process);
    endpoint->StartHandling();
    std::printf("hmpc control: %s; a policy older than %.0f ms falls back to its final knot's law\n", path.c_str(),
                1000 * options.max_policy_age);
    std::fflush(stdout);
    while (!stop.stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    endpoint.reset();  // no handler runs after this: the process may go
    process.Summary();
  }
  return 0;
}

int ControlCommand(const std::vector<std::string>& args) { return RunControl(args, nullptr, StopToken()); }

}  // namespace hmpc
