// The iLQG trajectory optimizer (seed, Algorithm I) on MuJoCo, one iteration per MPC cycle.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include "runtime/cost/behavior_library.h"
#include "runtime/cost/cost_derivatives.h"
#include "runtime/cost/cost_snapshot.h"
#include "runtime/cost/cost_state.h"
#include "runtime/model/robot_models.h"
#include "runtime/model/state.h"
#include "runtime/planner/backward_pass.h"
#include "runtime/planner/ilqg/trajectory.h"
#include "runtime/planner/knot_schedule.h"
#include "runtime/policy/linear_feedback_policy.h"
#include "runtime/util/thread_pool.h"

namespace hmpc {

struct IlqgOptions {
  KnotScheduleOptions schedule;
  int threads = 0;                 ///< workers for derivatives and line search; 0 = one per core
  double fd_epsilon = 1e-6;        ///< finite-difference step of mjd_transitionFD
  bool fd_centered = false;
  /// Finite differences at the first fd_exact_knots knots, then at every fd_stride-th knot and the last; the
  /// derivatives of the knots between are interpolated linearly in time (the late knots, which the policy
  /// never reaches, cost half as much). fd_stride 1 differentiates every knot.
  int fd_exact_knots = 3;
  int fd_stride = 2;
  /// A knot whose dynamics Jacobians (A, B, over the whole knot interval) have an entry larger than this, or
  /// one not finite, has differenced across a contact or joint limit that switched inside the perturbation;
  /// its derivatives are interpolated from the trusted knots around it, as a skipped knot's are. Ordinary
  /// knots of the standing humanoid peak at a few hundred; switched ones reach 1e6 to 1e12 once substeps are
  /// composed, and a single such knot makes every backward pass fail.
  double fd_jump_limit = 1e4;
  /// Line-search step sizes, rolled out in parallel. A step is acceptable when its actual cost reduction is
  /// at least min_reduction_ratio times the reduction the backward pass expected for it; the cheapest
  /// acceptable one is taken.
  std::vector<double> line_search = {1.0, 0.5, 0.25, 0.1, 0.03, 0.01};
  /// Roll the steps out this many at a time, in the order listed, and stop at the first batch with an
  /// acceptable step (the cheapest of that batch wins); the sweeps after the first try the first batch only.
  /// Most sweeps accept one of the first two steps, so with several sweeps per iteration this saves most of
  /// the line search. 0 rolls out every step at once. The batches do not depend on the thread count, so
  /// results stay the same on any machine.
  int line_search_batch = 0;
  double min_reduction_ratio = 0.0;
  double mu_initial = 1e-1;        ///< Levenberg-Marquardt regularization of Quu
  /// Floor of mu. Below it the gains grow large enough to destabilize the humanoid's stiff contacts; the
  /// standing humanoid stood in 6 of 6 seeds with 3e-2 and in 4 of 6 with 1e-2 (lockstep, 20 ms lag).
  double mu_min = 3e-2;
  double mu_max = 1e4;
  double mu_increase = 4;
  double mu_decrease = 0.5;
  int max_regularization_attempts = 12;
  /// A failed line search raises mu no higher than this; only a backward pass that fails raises it further.
  /// Without the bound, the warm-up (one state replanned until nothing improves) drives mu to mu_max, and the
  /// first second of control runs on weak gains.
  double mu_line_search_max = 1;
  /// Besides the open-loop shift of the previous controls, roll the warm start out with the previous policy's
  /// feedback and keep the cheaper of the two. Feedback alone is not safe: gains made for one knot grid, applied
  /// on a grid shifted by the policy lag with explicit integration at the long late steps, can blow up.
  bool warm_start_feedback = true;
  /// A rollout whose speeds exceed this (rad/s or m/s) has blown up numerically and counts as diverged.
  double max_speed = 100;
  double terminal_scale = 1.0;      ///< the terminal knot weighs like this many late steps
  double policy_feedback = 1.0;     ///< scales the gains the policy carries (0: open-loop policy)
  /// Run the cost machine inside every rollout: at each knot after the first, the knot's cost tries its
  /// transitions on the rolled-out state, and one that fires switches the cost (with its alterations) for the
  /// rest of the horizon. The plan then prepares for a switch it can see coming (a timed stance change, a foot
  /// about to reach its target) instead of meeting the new cost unprepared. False plans the whole horizon in
  /// the active cost, as the seed's Algorithm II does.
  bool predict_transitions = true;
  /// Rollouts integrate every knot interval in equal substeps no longer than this (seconds), the control held;
  /// finite differences take one substep at the knot and compose its Jacobians over the interval
  /// (A = As^n, B = (I + As + ... + As^(n-1)) Bs). Long steps of explicit Euler through soft contacts
  /// mispredict single support; substeps buy the accuracy of short steps for about 40 % more time per
  /// iteration. 0 (the default): one step per interval. A cost may set its own bound
  /// (CostDefinition::max_substep); MaxSubstep(cost) is the one an iteration in it uses. BENCHMARKS.md has what
  /// each choice measured.
  double max_substep = 0;
  /// Sweeps (backward pass and line search) per iteration, while each improves: the sweeps after the first
  /// reuse the first's dynamics and residual Jacobians and recompute only the cost derivatives at the new
  /// nominal, so a sweep costs a line search, not the finite differences.
  int sweeps = 1;
  /// Used by MpcAgent, which owns the timing: plan from the state predicted for when the policy takes over
  /// (the newest estimate rolled forward by the policy lag measured so far, under the policy the robot runs
  /// meanwhile), so that the policy's first and finest knots lie ahead of the robot instead of behind it.
  bool plan_ahead = true;
};

/// What one iteration did and how long each phase took.
struct IterationReport {
  bool improved = false;         ///< a line-search candidate lowered the cost
  double alpha = 0;              ///< the accepted step (0 when none was)
  double cost_before = 0;        ///< cost of the warm-start rollout
  double cost_after = 0;         ///< cost of the trajectory the policy follows
  double expected_reduction = 0; ///< of the accepted step
  double reduction_ratio = 0;    ///< actual over expected reduction of the accepted step
  double mu = 0;                 ///< regularization used by the backward pass
  int clamped_controls = 0;
  double rollout_ms = 0, derivatives_ms = 0, backward_ms = 0, line_search_ms = 0, total_ms = 0;
  bool backward_failed = false;  ///< no regularization up to mu_max made Quu positive definite
  int backward_attempts = 0;     ///< backward passes run (each failure raises mu and tries again)
  int sweeps = 0;                ///< backward pass and line search rounds run
  int line_search_rollouts = 0;  ///< line-search steps rolled out, over all sweeps
  bool warm_start_feedback = false;  ///< the warm start with the previous policy's feedback was the cheaper
  int predicted_switch_knot = 0;     ///< first knot of the followed trajectory in another cost; 0 for none
  int predicted_cost = -1;           ///< the cost at the last knot of the followed trajectory
  int jumped_knots = 0;              ///< differentiated knots whose Jacobians exceeded fd_jump_limit
  double max_substep = 0;            ///< the iteration's longest substep (IlqgPlanner::MaxSubstep)
  /// Not empty when a residual or a derivative was not finite at a finite state (a term that divides by zero,
  /// takes the root of a negative number, ...): what and where, naming the cost, the term and the residual's
  /// component. The iteration then stops and the policy stays the previous one.
  std::string non_finite;
};

/// One planning model, one behavior library, a thread pool, and the warm start between iterations.
class IlqgPlanner {
 public:
  /// Builds a planner for `model` (a planning model from LoadPlanningModel for `library`); null on failure,
  /// with the reason in `error`. The planner keeps per-worker copies of the model; `model` and `library`
  /// must outlive it.
  static std::unique_ptr<IlqgPlanner> Create(const mjModel* model, const BehaviorLibrary& library,
                                             const IlqgOptions& options, std::string* error);
  ~IlqgPlanner();
  IlqgPlanner(const IlqgPlanner&) = delete;
  IlqgPlanner& operator=(const IlqgPlanner&) = delete;

  /// One iLQG iteration from `state` under `snapshot`: warm-started rollout, derivatives of every knot in
  /// parallel, backward pass, parallel line search. Updates policy(). Throws std::invalid_argument when
  /// `snapshot` does not fit the library (weights of every cost's terms, the parameter vector, the cost index).
  IterationReport Iterate(const State& state, const CostSnapshot& snapshot);

  /// The newest policy (from the last Iterate).
  const LinearFeedbackPolicy& policy() const { return policy_; }
  /// The trajectory the newest policy follows.
  const Trajectory& nominal() const { return nominal_; }
  /// Forgets the warm start (the next rollout starts from zero controls) and resets the regularization.
  void Reset();

  const std::vector<double>& steps() const { return steps_; }
  int threads() const { return pool_.size(); }
  const IlqgOptions& options() const { return options_; }
  /// The longest substep of an iteration that starts in `cost`: the shorter of the planner's max_substep and
  /// the cost's own (CostDefinition::max_substep), where either is set; 0 when neither is (one step per
  /// interval).
  double MaxSubstep(int cost) const { return substeps_by_cost_[cost].longest; }
  const mjModel* model() const { return model_; }

  /// Number of knots differentiated by finite differences per iteration.
  int differentiated_knots() const { return static_cast<int>(fd_knots_.size()); }

  /// Times bare mjd_transitionFD at every knot of the current nominal, one after another on one thread:
  /// the floor the derivative phase is measured against (divide by threads()). Milliseconds.
  double BareFiniteDifferenceMs();

 private:
  struct Worker;
  IlqgPlanner(const mjModel* model, const BehaviorLibrary& library, const IlqgOptions& options,
              std::vector<int> ids);

  // The phases of Iterate, in order.
  void CheckSnapshot(const CostSnapshot& snapshot) const;
  void RolloutWarmStart(const State& state, const CostSnapshot& snapshot, IterationReport* report);
  void Differentiate(const CostSnapshot& snapshot, IterationReport* report);
  // Backward passes and line searches while they improve; false when no backward pass succeeded.
  bool Sweeps(const State& state, const CostSnapshot& snapshot, IterationReport* report);
  bool RegularizedBackwardPass(const LqModel& lq, BackwardPassResult* backward, IterationReport* report);
  // Takes the best acceptable step into the nominal; false when none lowered the cost.
  bool LineSearch(const State& state, const CostSnapshot& snapshot, const BackwardPassResult& backward, int pass,
                  IterationReport* report);
  void MakePolicy(const State& state, const CostSnapshot& snapshot);

  void LoadKnotIntoData(const Trajectory& trajectory, int knot, mjData* d) const;
  void SetUserdata(const CostState& cost_state, mjData* d) const;
  // Rolls out from `state`; control(i, d, ctrl) chooses the control of step i.
  template <typename ControlLaw>
  void Rollout(Worker& worker, const State& state, const CostSnapshot& snapshot, ControlLaw control,
               Trajectory* trajectory) const;
  void FiniteDifference(Worker& worker, int knot);
  /// Fills in the derivatives of the knots between trusted differentiated knots (skipped by fd_stride, or
  /// jumped); returns how many differentiated knots jumped.
  int InterpolateSkippedKnots();
  bool DerivativesJumped(int knot) const;
  void CostDerivativesAt(Worker& worker, int knot, const CostSnapshot& snapshot);
  void SaveCostState(const CostState& cost_state, const mjData* d, int knot, Trajectory* trajectory) const;

  const mjModel* model_;
  const BehaviorLibrary& library_;
  const IlqgOptions options_;
  std::vector<int> ids_;
  std::vector<char> predicts_;        // per cost: whether a rollout tries its transitions (any is predicted)
  std::vector<double> steps_;
  // How an iteration integrates the knot intervals.
  struct Substeps {
    double longest = 0;          // MaxSubstep of the cost
    std::vector<int> count;      // per interval: how many substeps
    std::vector<double> length;  // per interval: the substep (steps_[i] / count[i])
  };
  std::vector<Substeps> substeps_by_cost_;  // per cost
  const Substeps* substeps_ = nullptr;      // the current iteration's: its starting cost's
  int ndx_, nu_, nr_, np_, residual_address_;
  ThreadPool pool_;
  std::vector<std::unique_ptr<Worker>> workers_;

  Trajectory nominal_;
  std::vector<Trajectory> candidates_;
  LinearFeedbackPolicy policy_;
  bool have_policy_ = false;
  double mu_;
  std::vector<double> warm_k_;
  std::vector<double> gains_;  // feedback gains of the newest policy, knots x nu x ndx
  std::vector<double> ctrl_lower_, ctrl_upper_;
  // The local LQ model, one slot per knot.
  std::vector<double> A_, B_, lx_, lu_, lxx_, luu_, lux_;
  std::vector<double> C_, D_;  // residual Jacobians, knots x nr x ndx and knots x nr x nu
  // Where the nominal's residuals, or their or the dynamics' derivatives, are not finite at a finite state
  // (IterationReport::non_finite); empty when they all are.
  std::string FindNonFiniteResidual() const;
  std::string FindNonFiniteDerivative() const;
  std::string DescribeResidualRow(int knot, int row) const;
  std::vector<int> fd_knots_;  // the knots differentiated by finite differences, ascending
  std::vector<int> sources_;   // of those, the ones whose derivatives did not jump (reserved: fd_knots_' size)
  uint64_t sequence_ = 0;
};

}  // namespace hmpc
