#include "runtime/lcm/policy_message.h"

#include <cmath>

#include "runtime/lcm/finite.h"

namespace hmpc {
namespace {

std::string Int(long v) { return std::to_string(v); }

}  // namespace

void FillPolicyMessage(const LinearFeedbackPolicy& policy, const State& from, const PolicyProvenance& provenance,
                       int64_t utime, lcmt_policy* msg) {
  msg->utime = utime;
  msg->sequence = static_cast<int64_t>(policy.sequence);
  msg->spec_hash = provenance.spec_hash;
  msg->parameter_version = provenance.parameter_version;
  msg->cost = provenance.cost;
  msg->plan_time = policy.plan_time;
  msg->plan_nq = static_cast<int32_t>(from.qpos.size());
  msg->plan_nv = static_cast<int32_t>(from.qvel.size());
  msg->plan_qpos = from.qpos;
  msg->plan_qvel = from.qvel;
  msg->knots = policy.knots;
  msg->nq = policy.nq;
  msg->nv = policy.nv;
  msg->na = policy.na;
  msg->nu = policy.nu;
  msg->ndx = policy.ndx;
  const size_t k = static_cast<size_t>(policy.knots);
  msg->time.assign(policy.time.begin(), policy.time.begin() + k);
  msg->qpos_size = static_cast<int32_t>(k * policy.nq);
  msg->qpos.assign(policy.qpos.begin(), policy.qpos.begin() + msg->qpos_size);
  msg->qvel_size = static_cast<int32_t>(k * policy.nv);
  msg->qvel.assign(policy.qvel.begin(), policy.qvel.begin() + msg->qvel_size);
  msg->act_size = static_cast<int32_t>(k * policy.na);
  msg->act.assign(policy.act.begin(), policy.act.begin() + msg->act_size);
  msg->ctrl_size = static_cast<int32_t>(k * policy.nu);
  msg->ctrl.assign(policy.ctrl.begin(), policy.ctrl.begin() + msg->ctrl_size);
  msg->feedback_size = static_cast<int32_t>(k * policy.nu * policy.ndx);
  msg->feedback.assign(policy.feedback.begin(), policy.feedback.begin() + msg->feedback_size);
}

bool PolicyFromMessage(const lcmt_policy& msg, const mjModel* m, LinearFeedbackPolicy* policy, std::string* why) {
  const int ndx = 2 * m->nv + m->na;
  if (msg.nq != m->nq || msg.nv != m->nv || msg.na != m->na || msg.nu != m->nu || msg.ndx != ndx) {
    *why = "policy for a model with nq=" + Int(msg.nq) + " nv=" + Int(msg.nv) + " na=" + Int(msg.na) + " nu=" +
           Int(msg.nu) + " ndx=" + Int(msg.ndx) + ", this model has nq=" + Int(m->nq) + " nv=" + Int(m->nv) +
           " na=" + Int(m->na) + " nu=" + Int(m->nu) + " ndx=" + Int(ndx);
    return false;
  }
  const long k = msg.knots;
  if (k < 1 || k > 10000) {
    *why = "policy with " + Int(k) + " knots (1 to 10000 expected)";
    return false;
  }
  if (msg.qpos_size != k * m->nq || msg.qvel_size != k * m->nv || msg.act_size != k * m->na ||
      msg.ctrl_size != k * m->nu || msg.feedback_size != k * m->nu * ndx) {
    *why = "policy arrays do not match its " + Int(k) + " knots";
    return false;
  }
  if (!std::isfinite(msg.plan_time) || !AllFinite(msg.time) || !AllFinite(msg.qpos) || !AllFinite(msg.qvel) ||
      !AllFinite(msg.act) || !AllFinite(msg.ctrl) || !AllFinite(msg.feedback)) {
    *why = "policy " + Int(static_cast<long>(msg.sequence)) + " has a value that is not finite";
    return false;
  }
  for (long i = 1; i < k; i++) {
    if (!(msg.time[i] > msg.time[i - 1])) {
      *why = "policy knot times do not increase (knot " + Int(i) + ")";
      return false;
    }
  }
  policy->Allocate(m, static_cast<int>(k));
  std::copy(msg.time.begin(), msg.time.end(), policy->time.begin());
  std::copy(msg.qpos.begin(), msg.qpos.end(), policy->qpos.begin());
  std::copy(msg.qvel.begin(), msg.qvel.end(), policy->qvel.begin());
  std::copy(msg.act.begin(), msg.act.end(), policy->act.begin());
  std::copy(msg.ctrl.begin(), msg.ctrl.end(), policy->ctrl.begin());
  std::copy(msg.feedback.begin(), msg.feedback.end(), policy->feedback.begin());
  policy->plan_time = msg.plan_time;
  policy->sequence = static_cast<uint64_t>(msg.sequence);
  policy->Finalize(m);
  return true;
}

}  // namespace hmpc
