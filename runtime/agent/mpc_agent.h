// The MPC agent (seed, section II and Algorithm II): a planning thread that makes a new policy every
// iteration and a policy thread that evaluates the newest policy at a high rate.
#pragma once

#include <atomic>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "runtime/agent/agent_command.h"
#include "runtime/agent/cost_machine.h"
#include "runtime/cost/behavior_library.h"
#include "runtime/cost/cost_snapshot.h"
#include "runtime/model/robot_models.h"
#include "runtime/model/state.h"
#include "runtime/planner/ilqg/ilqg_planner.h"
#include "runtime/policy/linear_feedback_policy.h"
#include "runtime/util/triple_buffer.h"

namespace hmpc {

/// One planning iteration as the agent saw it.
struct IterationRecord {
  IterationReport report;
  double plan_time = 0;   ///< state time the iteration planned from
  int cost_index = 0;
  unsigned long sequence = 0;
  double plan_ahead = 0;  ///< seconds the planned-from state was predicted ahead of plan_time
};

/// Owns the planner and the hand-over of states and policies between the two threads.
///
/// Threads: the policy thread (the 1 kHz loop) calls PublishState and ComputeControl, which never lock or
/// allocate; the planning thread (StartPlanningThread, or a lockstep driver calling PlanIteration and
/// PublishPolicy) runs the optimizer; any thread may Submit commands and read the records.
class MpcAgent {
 public:
  static std::unique_ptr<MpcAgent> Create(const mjModel* planning_model, const BehaviorLibrary& library,
                                          const IlqgOptions& options, std::string* error);
  ~MpcAgent();

  // --- policy thread ---
  /// Hands the newest state estimate to the planner.
  void PublishState(const State& state);
  /// Evaluates the newest policy on `state` into `ctrl` (nu values); records the policy lag when a new
  /// policy is taken up. Zeros before the first policy.
  void ComputeControl(const State& state, double* ctrl);

  // --- planning thread ---
  /// One control cycle of Algorithm II on the newest published state: the cost machine tries the active cost's
  /// transitions (the first that fires switches, with its alterations); then queued commands are applied (a
  /// cost switch always; weight and parameter changes wait for the next cycle when a transition fired in this
  /// one); then one planning iteration, warm-started from the last whatever the cost. The new policy stays
  /// pending until PublishPolicy. Returns false when no state has been published yet.
  bool PlanIteration();
  /// The same, planning from the estimate predicted up to state time `start_time` whatever the measured lag
  /// (replay: a logged policy's first knot time); a time not after the estimate's plans from the estimate.
  bool PlanIterationFrom(double start_time);
  /// How far ahead the next iteration plans: with IlqgOptions::plan_ahead, the mean of the last policy lags
  /// (the policy thread's, or those ReportPolicyLag gave), within [0, a quarter of the horizon]; else 0.
  double PlanAhead() const;
  /// Records a policy lag measured elsewhere (a planner whose policies a controller in another process runs).
  /// Planning thread only, and not in a process whose policy thread calls ComputeControl.
  void ReportPolicyLag(double lag);
  /// Hands the pending policy to the policy thread.
  void PublishPolicy();
  /// Runs PlanIteration + PublishPolicy in a loop on a thread of its own until StopPlanningThread.
  void StartPlanningThread();
  void StopPlanningThread();

  // --- any thread ---
  /// Queues a command; it is applied before the next iteration.
  void Submit(const AgentCommand& command);
  std::vector<CommandResult> TakeCommandResults();
  /// The records of the iterations since the last take, oldest first. The agent keeps at most
  /// kHistoryCapacity untaken records (the oldest go first), so a process that never takes them (hmpc plan)
  /// does not grow.
  std::vector<IterationRecord> TakeIterationRecords();
  /// Iterations run so far.
  long iteration_count() const;
  /// Policy lags (seconds) seen by the policy thread: time of first use minus plan time, per policy (the last
  /// kLagCapacity).
  std::vector<double> PolicyLags() const;
  /// The newest of them (0 before the first).
  double LastPolicyLag() const;
  /// The newest iteration's record (zeros before the first).
  IterationRecord LastIteration() const;
  /// The cost switches since the last take, by transition or by the operator, in order (at most
  /// kHistoryCapacity kept, as the records).
  std::vector<CostSwitch> TakeSwitches();
  /// Switches so far, and the newest (valid when switch_count() > 0).
  long switch_count() const;
  CostSwitch LastSwitch() const;

  static constexpr size_t kHistoryCapacity = 1 << 16;
  /// The current parameter vector (planning thread's view; a copy).
  std::vector<double> Parameters() const;
  /// Seconds the active cost has been active at state time `time`.
  double TimeInCost(double time) const;
  /// The estimate the last iteration planned from (planning thread only); with plan-ahead the planner started
  /// from this state predicted IterationRecord::plan_ahead seconds later.
  const State& planning_state() const { return planning_state_; }

  const BehaviorLibrary& library() const { return library_; }
  const IlqgPlanner& planner() const { return *planner_; }
  /// IlqgPlanner::BareFiniteDifferenceMs on the current nominal (for benchmarks; not while the planning thread
  /// runs).
  double BareFiniteDifferenceMs();
  /// Index of the active cost and the current weights of a cost (planning thread's view; copies).
  int active_cost() const { return active_cost_.load(); }
  std::vector<double> Weights(int cost_index) const;

  /// The operator's pause: while paused, PlanIteration plans nothing and returns false, so the robot runs on
  /// the last policy (past its last knot, that knot's law); resuming plans again from the newest state. A
  /// lockstep loop, whose robot time advances with the iterations, holds the robot while paused.
  void SetPaused(bool paused) { paused_.store(paused); }
  bool paused() const { return paused_.load(); }
  /// Iterations that met a residual or a derivative that was not finite (IterationReport::non_finite) and so
  /// published no policy, and the first one's report.
  long non_finite_count() const;
  std::string FirstNonFinite() const;
  /// The newest command result and how many there have been (a reader that does not take them, as a viewer).
  CommandResult LastCommandResult() const;
  long command_result_count() const;
  /// Keeps a copy of each policy PublishPolicy hands over, for a viewer on another thread. Off until called:
  /// the copy costs the planning thread a short lock and a copy of the policy every iteration.
  void WatchPolicies() { watching_.store(true); }
  /// Copies the newest published policy into `out`, and the estimate it was planned from into `from`, when its
  /// sequence is not `seen`; false when there is none newer (or WatchPolicies was not called).
  bool CopyPublishedPolicy(uint64_t seen, LinearFeedbackPolicy* out, State* from) const;

 private:
  MpcAgent(const mjModel* planning_model, const BehaviorLibrary& library, std::unique_ptr<IlqgPlanner> planner,
           std::unique_ptr<CostMachine> machine);
  void ApplyCommands(double time, bool transition_fired);
  // Plans from the estimate predicted up to start_time, or by PlanAhead() past the estimate's time without one.
  bool PlanIterationStartingAt(std::optional<double> start_time);
  // Rolls `from` forward to start_time under the newest policy, in the substeps of an iteration in `cost`.
  void PredictState(const State& from, double start_time, int cost, State* out);
  CommandResult Apply(const AgentCommand& command, double time);

  const mjModel* model_;
  const BehaviorLibrary& library_;
  std::unique_ptr<IlqgPlanner> planner_;
  std::unique_ptr<CostMachine> machine_;

  TripleBuffer<State> states_;
  TripleBuffer<LinearFeedbackPolicy> policies_;
  PolicyEvaluator evaluator_;          // policy thread's
  std::atomic<bool> have_state_{false};
  bool pending_ = false;

  // The state a cycle plans from: the newest estimate, with the mocap targets the agent owns (the operator's and
  // the alterations'), which the estimate does not carry.
  State planning_state_;
  // The state predicted plan_ahead seconds past the estimate, and what predicts it (the planning thread's).
  State predicted_state_;
  UniqueModel predict_model_;
  UniqueData predict_data_;
  PolicyEvaluator predict_evaluator_;
  std::vector<double> mocap_pos_, mocap_quat_;

  // Cost state, owned by the planning thread; guarded by mutex_ for readers on other threads.
  mutable std::mutex mutex_;
  std::vector<std::vector<double>> weights_;  // per cost, per term: weights are not shared across costs
  CostState cost_state_;
  std::atomic<int> active_cost_{0};
  std::deque<AgentCommand> commands_;
  std::vector<CommandResult> results_;
  std::deque<IterationRecord> records_;  // untaken
  IterationRecord last_record_;
  long iteration_count_ = 0;
  std::deque<CostSwitch> switches_;      // untaken
  CostSwitch last_switch_;
  long switch_count_ = 0;
  CommandResult last_result_;
  long non_finite_count_ = 0;
  std::string first_non_finite_;
  long result_count_ = 0;
  std::atomic<bool> paused_{false};
  // The watched copy of the newest published policy, under its own lock (copied while mutex_ is free).
  std::atomic<bool> watching_{false};
  mutable std::mutex watched_mutex_;
  LinearFeedbackPolicy watched_policy_;
  State watched_from_;
  void RecordSwitch(const CostSwitch& event);  // with mutex_ held

  // Policy lags, written by the policy thread into preallocated slots.
  static constexpr size_t kLagCapacity = 1 << 16;
  std::unique_ptr<std::atomic<double>[]> lags_;
  std::atomic<size_t> lag_count_{0};
  unsigned long last_sequence_ = 0;

  std::thread thread_;
  std::atomic<bool> running_{false};
};

}  // namespace hmpc
