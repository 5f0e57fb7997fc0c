// The policy message: a LinearFeedbackPolicy with what a controller needs to trust it (sequence, spec hash,
// parameter version, the state it was planned from), and the checks a received one must pass.
#pragma once

#include <mujoco/mujoco.h>

#include <string>

#include "hmpc/lcmt_policy.hpp"
#include "runtime/model/state.h"
#include "runtime/policy/linear_feedback_policy.h"

namespace hmpc {

struct PolicyProvenance {
  std::string spec_hash;
  int64_t parameter_version = 0;
  std::string cost;
};

/// Fills `msg` from `policy`, planned from `from` (its qpos and qvel are sent along).
void FillPolicyMessage(const LinearFeedbackPolicy& policy, const State& from, const PolicyProvenance& provenance,
                       int64_t utime, lcmt_policy* msg);

/// Reads `msg` into `policy` (allocated here for the message's knots of model `m`, then Finalized). False, and
/// why, when a size does not match the model or the knot count, a value is not finite, or the knot times do not
/// increase.
bool PolicyFromMessage(const lcmt_policy& msg, const mjModel* m, LinearFeedbackPolicy* policy, std::string* why);

}  // namespace hmpc
