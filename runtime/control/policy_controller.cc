#include "runtime/control/policy_controller.h"

#include <algorithm>

#include "runtime/lcm/policy_message.h"

namespace hmpc {
namespace {

LinearFeedbackPolicy EmptyPolicy(const mjModel* m) {
  LinearFeedbackPolicy p;
  p.Allocate(m, 1);
  p.knots = 0;
  return p;
}

}  // namespace

PolicyController::PolicyController(const mjModel* m, const ControllerOptions& options)
    : model_(m), options_(options), policies_(EmptyPolicy(m)), evaluator_(m), hold_qpos_(m->nq, 0.0) {}

bool PolicyController::OfferPolicy(const lcmt_policy& msg, std::string* why) {
  if (msg.sequence <= 0 || static_cast<uint64_t>(msg.sequence) <= last_sequence_) {
    *why = "policy " + std::to_string(msg.sequence) + " is not newer than policy " + std::to_string(last_sequence_);
    rejected_++;
    return false;
  }
  if (!PolicyFromMessage(msg, model_, &policies_.write_buffer(), why)) {
    rejected_++;
    return false;
  }
  last_sequence_ = static_cast<uint64_t>(msg.sequence);
  policies_.Publish();
  accepted_++;
  return true;
}

ControlTick PolicyController::Compute(const State& state, double* ctrl) {
  if (policies_.Fetch()) have_policy_ = true;
  ControlTick tick;
  const LinearFeedbackPolicy& policy = policies_.read_buffer();
  if (!have_policy_) {
    tick.reason = "no policy yet: holding the posture with damping";
  } else {
    tick.policy_sequence = policy.sequence;
    tick.policy_age = state.time - policy.plan_time;
    if (tick.policy_age > options_.max_policy_age) {
      tick.reason = "policy stale: holding the last policy's final knot";
    } else if (tick.policy_age < -0.5) {
      tick.reason = "policy from the future (clocks disagree): holding its final knot";
    } else {
      tick.mode = ControlMode::kPolicy;
    }
  }
  if (tick.mode == ControlMode::kPolicy) {
    holding_ = false;
    evaluator_.Evaluate(policy, state.time, state.qpos.data(), state.qvel.data(), state.act.data(), ctrl);
  } else if (have_policy_) {
    // The final knot's law, whatever the time: past its last knot a policy holds that knot's law.
    holding_ = false;
    evaluator_.Evaluate(policy, policy.time[policy.knots - 1] + 1, state.qpos.data(), state.qvel.data(),
                        state.act.data(), ctrl);
  } else {
    Fallback(state, ctrl);
  }
  return tick;
}

void PolicyController::Fallback(const State& state, double* ctrl) {
  const mjModel* m = model_;
  if (!holding_) {
    std::copy(state.qpos.begin(), state.qpos.end(), hold_qpos_.begin());
    holding_ = true;
  }
  for (int i = 0; i < m->nu; i++) {
    ctrl[i] = 0;
    if (m->actuator_trntype[i] != mjTRN_JOINT) continue;
    const int j = m->actuator_trnid[2 * i];
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) continue;
    const int q = m->jnt_qposadr[j], v = m->jnt_dofadr[j];
    const double torque = options_.stiffness * (hold_qpos_[q] - state.qpos[q]) - options_.damping * state.qvel[v];
    const double gear = m->actuator_gear[6 * i] != 0 ? m->actuator_gear[6 * i] : 1;
    double u = torque / gear;
    if (m->actuator_ctrllimited[i]) u = std::min(std::max(u, m->actuator_ctrlrange[2 * i]), m->actuator_ctrlrange[2 * i + 1]);
    ctrl[i] = u;
  }
}

}  // namespace hmpc
