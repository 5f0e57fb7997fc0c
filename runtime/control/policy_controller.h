// The 1 kHz controller of the multi-process system: evaluates the newest good policy on the newest state, and
// falls back to holding the posture with damping when no fresh good policy is there.
#pragma once

#include <mujoco/mujoco.h>

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "hmpc/lcmt_policy.hpp"
#include "runtime/model/state.h"
#include "runtime/policy/linear_feedback_policy.h"
#include "runtime/util/triple_buffer.h"

namespace hmpc {

/// The fallback, when no fresh good policy is there: the last good policy's law at its final knot (its
/// reference state and feedback gains, frozen: a stabilizing law around where the plan ended), or, before any
/// policy arrived, joint torques stiffness * (q_hold - q) - damping * qdot around the posture when it began.
struct ControllerOptions {
  /// A policy older than this (robot time since the state it was planned from) is stale: fall back.
  double max_policy_age = 0.15;
  double stiffness = 20;  ///< N m / rad
  double damping = 4;     ///< N m s / rad
};

enum class ControlMode { kPolicy, kFallback };

/// What one control tick did.
struct ControlTick {
  ControlMode mode = ControlMode::kFallback;
  const char* reason = "";     ///< why it fell back (a static string, so the tick does not allocate)
  uint64_t policy_sequence = 0;
  double policy_age = 0;       ///< state time minus the policy's plan time
};

class PolicyController {
 public:
  PolicyController(const mjModel* m, const ControllerOptions& options);

  /// Receiving thread: checks `msg` (sizes, finite values, increasing knots, a sequence newer than the last
  /// accepted one) and hands it to the control thread. False and why when refused.
  bool OfferPolicy(const lcmt_policy& msg, std::string* why);

  /// Control thread (no allocation, no lock): controls for `state` into `ctrl` (nu values).
  ControlTick Compute(const State& state, double* ctrl);

  uint64_t accepted() const { return accepted_.load(); }
  uint64_t rejected() const { return rejected_.load(); }

 private:
  void Fallback(const State& state, double* ctrl);

  const mjModel* model_;
  ControllerOptions options_;
  TripleBuffer<LinearFeedbackPolicy> policies_;
  PolicyEvaluator evaluator_;
  uint64_t last_sequence_ = 0;  // receiving thread's
  bool have_policy_ = false;    // control thread's
  bool holding_ = false;
  std::vector<double> hold_qpos_;
  std::atomic<uint64_t> accepted_{0}, rejected_{0};
};

}  // namespace hmpc
