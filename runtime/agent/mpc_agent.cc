#include "runtime/agent/mpc_agent.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "runtime/agent/command_check.h"
#include "runtime/model/planning_dynamics.h"

namespace hmpc {
namespace {

State EmptyState(const mjModel* m) {
  State s;
  s.Allocate(m);
  return s;
}

LinearFeedbackPolicy EmptyPolicy(const mjModel* m, int knots) {
  LinearFeedbackPolicy p;
  p.Allocate(m, knots);
  p.knots = 0;  // no law until the first publication; storage stays allocated
  return p;
}

}  // namespace

std::unique_ptr<MpcAgent> MpcAgent::Create(const mjModel* planning_model, const BehaviorLibrary& library,
                                           const IlqgOptions& options, std::string* error) {
  std::unique_ptr<IlqgPlanner> planner = IlqgPlanner::Create(planning_model, library, options, error);
  if (!planner) return nullptr;
  std::unique_ptr<CostMachine> machine = CostMachine::Create(planning_model, library, error);
  if (!machine) return nullptr;
  return std::unique_ptr<MpcAgent>(new MpcAgent(planning_model, library, std::move(planner), std::move(machine)));
}

MpcAgent::MpcAgent(const mjModel* planning_model, const BehaviorLibrary& library,
                   std::unique_ptr<IlqgPlanner> planner, std::unique_ptr<CostMachine> machine)
    : model_(planning_model),
      library_(library),
      planner_(std::move(planner)),
      machine_(std::move(machine)),
      states_(EmptyState(planning_model)),
      policies_(EmptyPolicy(planning_model, planner_->options().schedule.knots)),
      evaluator_(planning_model),
      predict_model_(CopyModel(planning_model)),
      predict_data_(mj_makeData(predict_model_.get())),
      predict_evaluator_(planning_model),
      lags_(new std::atomic<double>[kLagCapacity]) {
  weights_ = library.DefaultWeights();
  cost_state_.parameters = library.DefaultParameters();
  const int start = library.default_cost.empty() ? 0 : library.CostIndex(library.default_cost);
  cost_state_.cost = start < 0 ? 0 : start;
  active_cost_ = cost_state_.cost;
  planning_state_.Allocate(planning_model);
  predicted_state_.Allocate(planning_model);
  // Mocap targets start where the model puts them.
  for (int b = 0; b < planning_model->nbody; b++) {
    const int id = planning_model->body_mocapid[b];
    if (id < 0) continue;
    std::copy(planning_model->body_pos + 3 * b, planning_model->body_pos + 3 * b + 3, planning_state_.mocap_pos.begin() + 3 * id);
    std::copy(planning_model->body_quat + 4 * b, planning_model->body_quat + 4 * b + 4, planning_state_.mocap_quat.begin() + 4 * id);
  }
  mocap_pos_ = planning_state_.mocap_pos;
  mocap_quat_ = planning_state_.mocap_quat;
}

MpcAgent::~MpcAgent() { StopPlanningThread(); }

void MpcAgent::PublishState(const State& state) {
  State& slot = states_.write_buffer();
  slot.time = state.time;
  std::copy(state.qpos.begin(), state.qpos.end(), slot.qpos.begin());
  std::copy(state.qvel.begin(), state.qvel.end(), slot.qvel.begin());
  std::copy(state.act.begin(), state.act.end(), slot.act.begin());
  std::copy(state.mocap_pos.begin(), state.mocap_pos.end(), slot.mocap_pos.begin());
  std::copy(state.mocap_quat.begin(), state.mocap_quat.end(), slot.mocap_quat.begin());
  states_.Publish();
  have_state_.store(true, std::memory_order_release);
}

void MpcAgent::ComputeControl(const State& state, double* ctrl) {
  if (policies_.Fetch()) {
    const LinearFeedbackPolicy& p = policies_.read_buffer();
    if (p.sequence != last_sequence_) {
      last_sequence_ = p.sequence;
      ReportPolicyLag(state.time - p.plan_time);
    }
  }
  evaluator_.Evaluate(policies_.read_buffer(), state.time, state.qpos.data(), state.qvel.data(),
                      state.act.data(), ctrl);
}

bool MpcAgent::PlanIteration() { return PlanIterationStartingAt(std::nullopt); }

bool MpcAgent::PlanIterationFrom(double start_time) { return PlanIterationStartingAt(start_time); }

double MpcAgent::PlanAhead() const {
  if (!planner_->options().plan_ahead) return 0;
  const size_t count = lag_count_.load(std::memory_order_acquire);
  const size_t n = std::min<size_t>(count, 4);
  if (n == 0) return 0;
  double sum = 0;
  for (size_t i = count - n; i < count; i++) sum += lags_[i % kLagCapacity].load(std::memory_order_relaxed);
  return std::min(std::max(sum / n, 0.0), 0.25 * planner_->options().schedule.horizon);
}

// One writer: the policy thread (ComputeControl), or the planning thread where policies run elsewhere.
void MpcAgent::ReportPolicyLag(double lag) {
  const size_t slot = lag_count_.load(std::memory_order_relaxed);
  lags_[slot % kLagCapacity].store(lag, std::memory_order_relaxed);
  lag_count_.store(slot + 1, std::memory_order_release);
}

void MpcAgent::PredictState(const State& from, double start_time, int cost, State* out) {
  const LinearFeedbackPolicy& policy = planner_->policy();
  *out = from;  // equal sizes: no allocation
  // The lead from the two times, so that a replay given the logged start time steps exactly as the planner did.
  const double lead = start_time - from.time;
  if (!(lead > 0) || policy.knots == 0) return;
  // The robot runs the newest policy until the next one arrives; roll it out in the planning model's steps.
  const IlqgOptions& options = planner_->options();
  const double substep = planner_->MaxSubstep(cost);
  const double longest = substep > 0 ? substep : options.schedule.first_step;
  const int steps = std::max(1, static_cast<int>(std::ceil(lead / longest - 1e-9)));
  mjModel* m = predict_model_.get();
  mjData* d = predict_data_.get();
  m->opt.timestep = lead / steps;
  from.ToData(d);
  mju_zero(d->qacc_warmstart, m->nv);  // no history: the same estimate always predicts the same state
  for (int k = 0; k < steps; k++) {
    predict_evaluator_.Evaluate(policy, d->time, d->qpos, d->qvel, d->act, d->ctrl);
    PlanningStep(m, d, StepSensors::kSkip);
  }
  out->FromData(d);
  out->time = start_time;  // exact, whatever the steps' rounding
  // A prediction that blew up (a contact the soft planning model mispredicts) is worth less than the estimate.
  if (!out->IsFinite()) *out = from;
}

bool MpcAgent::PlanIterationStartingAt(std::optional<double> start_time) {
  if (!have_state_.load(std::memory_order_acquire) || paused_.load()) return false;
  // The planner's own copy of the newest state: Fetch keeps the previous one if nothing new arrived.
  states_.Fetch();
  const State& estimate = states_.read_buffer();
  State& state = planning_state_;
  state.time = estimate.time;
  std::copy(estimate.qpos.begin(), estimate.qpos.end(), state.qpos.begin());
  std::copy(estimate.qvel.begin(), estimate.qvel.end(), state.qvel.begin());
  std::copy(estimate.act.begin(), estimate.act.end(), state.act.begin());
  std::copy(mocap_pos_.begin(), mocap_pos_.end(), state.mocap_pos.begin());
  std::copy(mocap_quat_.begin(), mocap_quat_.end(), state.mocap_quat.begin());

  bool switched = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    CostSwitch event;
    if (machine_->Step(&state, &cost_state_, weights_[cost_state_.cost].data(), &event)) {
      switched = true;
      active_cost_ = cost_state_.cost;
      std::copy(state.mocap_pos.begin(), state.mocap_pos.end(), mocap_pos_.begin());
      std::copy(state.mocap_quat.begin(), state.mocap_quat.end(), mocap_quat_.begin());
      RecordSwitch(event);
    }
  }
  ApplyCommands(state.time, switched);

  CostSnapshot snapshot;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    snapshot.cost_index = cost_state_.cost;
    snapshot.weights = weights_;
    snapshot.parameters = cost_state_.parameters;
    snapshot.cost_entered_time = cost_state_.entered_time;
  }
  // The estimate's time is known only now, after the fetch.
  PredictState(state, start_time ? *start_time : state.time + PlanAhead(), snapshot.cost_index, &predicted_state_);
  IterationRecord record;
  record.report = planner_->Iterate(predicted_state_, snapshot);
  record.plan_time = state.time;
  record.plan_ahead = predicted_state_.time - state.time;
  record.cost_index = snapshot.cost_index;
  record.sequence = planner_->policy().sequence;

  // Copy into the policy hand-over's write slot: the vectors have equal sizes, so assignment reuses their storage.
  // Its plan time is the estimate's, so that the lag the policy thread measures is the whole delay. An
  // iteration that met a value that is not finite made no policy: the robot keeps the last good one.
  const bool refused = !record.report.non_finite.empty();
  if (!refused) {
    policies_.write_buffer() = planner_->policy();
    policies_.write_buffer().plan_time = state.time;
    pending_ = true;
  }

  std::lock_guard<std::mutex> lock(mutex_);
  if (refused) {
    non_finite_count_++;
    if (non_finite_count_ == 1) first_non_finite_ = record.report.non_finite;
  }
  records_.push_back(record);
  if (records_.size() > kHistoryCapacity) records_.pop_front();
  last_record_ = record;
  iteration_count_++;
  return true;
}

void MpcAgent::RecordSwitch(const CostSwitch& event) {
  switches_.push_back(event);
  if (switches_.size() > kHistoryCapacity) switches_.pop_front();
  last_switch_ = event;
  switch_count_++;
}

void MpcAgent::PublishPolicy() {
  if (!pending_) return;
  if (watching_.load()) {
    std::lock_guard<std::mutex> lock(watched_mutex_);
    watched_policy_ = policies_.write_buffer();
    watched_from_ = planning_state_;
  }
  policies_.Publish();
  pending_ = false;
}

void MpcAgent::StartPlanningThread() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] {
    while (running_.load()) {
      if (PlanIteration()) {
        PublishPolicy();
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
  });
}

void MpcAgent::StopPlanningThread() {
  running_.store(false);
  if (thread_.joinable()) thread_.join();
}

void MpcAgent::Submit(const AgentCommand& command) {
  std::lock_guard<std::mutex> lock(mutex_);
  commands_.push_back(command);
}

std::vector<CommandResult> MpcAgent::TakeCommandResults() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<CommandResult> out;
  out.swap(results_);
  return out;
}

std::vector<IterationRecord> MpcAgent::TakeIterationRecords() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<IterationRecord> out(records_.begin(), records_.end());
  records_.clear();
  return out;
}

long MpcAgent::iteration_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return iteration_count_;
}

IterationRecord MpcAgent::LastIteration() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_record_;
}

double MpcAgent::LastPolicyLag() const {
  const size_t count = lag_count_.load(std::memory_order_acquire);
  return count == 0 ? 0.0 : lags_[(count - 1) % kLagCapacity].load(std::memory_order_relaxed);
}

std::vector<double> MpcAgent::PolicyLags() const {
  const size_t count = lag_count_.load(std::memory_order_acquire);
  const size_t n = std::min(count, kLagCapacity);
  std::vector<double> out;
  out.reserve(n);
  for (size_t i = count - n; i < count; i++) out.push_back(lags_[i % kLagCapacity].load());
  return out;
}

double MpcAgent::BareFiniteDifferenceMs() { return planner_->BareFiniteDifferenceMs(); }

std::vector<CostSwitch> MpcAgent::TakeSwitches() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<CostSwitch> out(switches_.begin(), switches_.end());
  switches_.clear();
  return out;
}

long MpcAgent::switch_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return switch_count_;
}

CostSwitch MpcAgent::LastSwitch() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_switch_;
}

std::vector<double> MpcAgent::Parameters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return cost_state_.parameters;
}

double MpcAgent::TimeInCost(double time) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return time - cost_state_.entered_time;
}

std::vector<double> MpcAgent::Weights(int cost_index) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return weights_.at(cost_index);
}

long MpcAgent::non_finite_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return non_finite_count_;
}

std::string MpcAgent::FirstNonFinite() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return first_non_finite_;
}

CommandResult MpcAgent::LastCommandResult() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_result_;
}

long MpcAgent::command_result_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return result_count_;
}

bool MpcAgent::CopyPublishedPolicy(uint64_t seen, LinearFeedbackPolicy* out, State* from) const {
  std::lock_guard<std::mutex> lock(watched_mutex_);
  if (watched_policy_.knots == 0 || watched_policy_.sequence == seen) return false;
  *out = watched_policy_;
  *from = watched_from_;
  return true;
}

void MpcAgent::ApplyCommands(double time, bool transition_fired) {
  std::deque<AgentCommand> pending, deferred;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending.swap(commands_);
  }
  for (const AgentCommand& c : pending) {
    // Algorithm II: the operator's weight and parameter changes apply in a cycle without a transition, so that
    // they act on the cost the machine has settled on.
    if (transition_fired && c.kind != AgentCommand::Kind::kSwitchCost) {
      deferred.push_back(c);
      continue;
    }
    CommandResult result = Apply(c, time);
    std::lock_guard<std::mutex> lock(mutex_);
    results_.push_back(result);
    last_result_ = result;
    result_count_++;
  }
  if (!deferred.empty()) {
    std::lock_guard<std::mutex> lock(mutex_);
    commands_.insert(commands_.begin(), deferred.begin(), deferred.end());
  }
}

CommandResult MpcAgent::Apply(const AgentCommand& c, double time) {
  CommandResult r;
  r.id = c.id;
  r.time = time;
  std::lock_guard<std::mutex> lock(mutex_);
  r.message = CommandError(library_, c, cost_state_.cost);
  if (!r.message.empty()) return r;
  r.accepted = true;
  switch (c.kind) {
    case AgentCommand::Kind::kSwitchCost: {
      const int index = library_.CostIndex(c.cost);
      if (index != cost_state_.cost) {
        RecordSwitch({time, cost_state_.cost, index, -1, "operator"});
        cost_state_.cost = index;
        cost_state_.entered_time = time;
        active_cost_ = index;
      }
      r.message = "switched to cost '" + c.cost + "'";
      return r;
    }
    case AgentCommand::Kind::kSetWeight: {
      const int cost_index = c.cost.empty() ? cost_state_.cost : library_.CostIndex(c.cost);
      const CostDefinition& cost = library_.costs[cost_index];
      for (size_t k = 0; k < cost.terms.size(); k++) {
        if (cost.terms[k].name == c.term) weights_[cost_index][k] = c.values[0];
      }
      r.message = "weight of '" + cost.name + "." + c.term + "' set to " + std::to_string(c.values[0]);
      return r;
    }
    case AgentCommand::Kind::kSetParameter: {
      const ParameterDefinition& p = library_.parameters[library_.ParameterIndex(c.parameter)];
      for (size_t i = 0; i < c.values.size(); i++) cost_state_.parameters[p.offset + i] = c.values[i];
      r.message = "parameter '" + p.name + "' set";
      return r;
    }
  }
  r.accepted = false;
  r.message = "unknown command";
  return r;
}

}  // namespace hmpc
