#include "runtime/view/run_feed.h"

#include <algorithm>
#include <cstdio>

#include "runtime/lcm/operator_command_message.h"
#include "runtime/lcm/planner_settings_message.h"
#include "runtime/lcm/planner_status_message.h"
#include "runtime/lcm/policy_message.h"
#include "runtime/system/lcm_transport.h"

namespace hmpc {

RunFeed::RunFeed(MpcAgent& agent, const mjModel* robot_model, std::string scenario, PlanningContacts contacts,
                 const EstimatedState* estimated)
    : agent_(agent),
      robot_model_(robot_model),
      states_([robot_model] {
        StateSample s;
        s.qpos.assign(robot_model->nq, 0);
        s.qvel.assign(robot_model->nv, 0);
        s.act.assign(robot_model->na, 0);
        s.truth_qpos.assign(robot_model->nq, 0);
        s.truth_qvel.assign(robot_model->nv, 0);
        return s;
      }()),
      estimated_(estimated != nullptr && !estimated->shadow() ? estimated : nullptr) {
  estimate_.Allocate(robot_model);
  truth_qpos_.assign(robot_model->nq, 0);
  truth_qvel_.assign(robot_model->nv, 0);
  truth_.nq = robot_model->nq;
  truth_.nv = robot_model->nv;
  truth_.na = 0;
  truth_.qpos.assign(robot_model->nq, 0);
  truth_.qvel.assign(robot_model->nv, 0);
  agent_.WatchPolicies();
  FillPlannerSettings(agent_.planner().options(), contacts, agent_.planner().threads(), &status_);
  status_.scenario = std::move(scenario);
  state_.nq = robot_model->nq;
  state_.nv = robot_model->nv;
  state_.na = robot_model->na;
  state_.qpos.assign(robot_model->nq, 0);
  state_.qvel.assign(robot_model->nv, 0);
  state_.act.assign(robot_model->na, 0);
}

void RunFeed::Record(const mjData* d) {
  StateSample& s = states_.write_buffer();
  const int nq = robot_model_->nq, nv = robot_model_->nv;
  if (estimated_ != nullptr) {
    // The estimate the loop read before this step, of the time the last step ended at.
    estimated_->LastEstimate(&estimate_);
    s.time = estimate_.time;
    std::copy(estimate_.qpos.begin(), estimate_.qpos.end(), s.qpos.begin());
    std::copy(estimate_.qvel.begin(), estimate_.qvel.end(), s.qvel.begin());
    std::copy(d->act, d->act + robot_model_->na, s.act.begin());
    s.has_truth = truth_time_ == estimate_.time;
    std::copy(truth_qpos_.begin(), truth_qpos_.end(), s.truth_qpos.begin());
    std::copy(truth_qvel_.begin(), truth_qvel_.end(), s.truth_qvel.begin());
    truth_time_ = d->time;
    std::copy(d->qpos, d->qpos + nq, truth_qpos_.begin());
    std::copy(d->qvel, d->qvel + nv, truth_qvel_.begin());
  } else {
    s.time = d->time;
    std::copy(d->qpos, d->qpos + nq, s.qpos.begin());
    std::copy(d->qvel, d->qvel + nv, s.qvel.begin());
    std::copy(d->act, d->act + robot_model_->na, s.act.begin());
  }
  states_.Publish();
  recorded_.fetch_add(1, std::memory_order_release);
}

void RunFeed::FillStatus() {
  // The iteration's status as the planner process publishes it; the terms' costs, which it evaluates at the
  // planned-from state, stay 0 here (the window shows the weights).
  const IterationRecord record = agent_.LastIteration();
  FillIterationStatus(agent_, record, &status_);
  status_.utime = NowMicros();
  status_.policy_sequence = static_cast<int64_t>(record.sequence);
  status_.paused = agent_.paused();
  status_.policy_lag_ms = 1000 * agent_.LastPolicyLag();
}

void RunFeed::Read(LiveSnapshot* snapshot, bool with_policy) {
  if (recorded_.load(std::memory_order_acquire) > 0 && states_.Fetch()) {
    const StateSample& s = states_.read_buffer();
    state_.time = s.time;
    std::copy(s.qpos.begin(), s.qpos.end(), state_.qpos.begin());
    std::copy(s.qvel.begin(), s.qvel.end(), state_.qvel.begin());
    std::copy(s.act.begin(), s.act.end(), state_.act.begin());
    states_read_++;
    if (s.has_truth) {
      truth_.time = s.time;
      std::copy(s.truth_qpos.begin(), s.truth_qpos.end(), truth_.qpos.begin());
      std::copy(s.truth_qvel.begin(), s.truth_qvel.end(), truth_.qvel.begin());
      truths_read_++;
    }
  }
  // A new status for every iteration, every command answered and every pause or resume, as the planner
  // process publishes one.
  const long iterations = agent_.iteration_count();
  const long results = agent_.command_result_count();
  const bool paused = agent_.paused();
  if (iterations != iterations_seen_ || results != results_seen_ || paused != paused_seen_ || local_answer_) {
    FillStatus();
    if (results != results_seen_) {
      const CommandResult r = agent_.LastCommandResult();
      status_.command_id = static_cast<int64_t>(r.id);
      status_.command_accepted = r.accepted;
      status_.command_message = r.message;
    }
    if (local_answer_) {
      status_.command_id = local_id_;
      status_.command_accepted = local_accepted_;
      status_.command_message = local_message_;
      local_answer_ = false;
    }
    iterations_seen_ = iterations;
    results_seen_ = results;
    paused_seen_ = paused;
    statuses_++;
  }
  if (with_policy && agent_.CopyPublishedPolicy(policy_.sequence, &policy_, &policy_from_)) {
    FillPolicyMessage(policy_, policy_from_, {agent_.library().content_hash, 0, agent_.library().costs[policy_.cost_index].name},
                      NowMicros(), &policy_message_);
    policies_++;
  }
  snapshot->state = state_;
  if (truths_read_ > 0) {
    snapshot->truth = truth_;
    snapshot->truth_paired = truth_.time == state_.time;
    snapshot->truths = truths_read_;
  }
  snapshot->status = status_;
  snapshot->states = states_read_;
  snapshot->statuses = statuses_;
  if (with_policy && snapshot->policies != policies_) {
    snapshot->policy = policy_message_;
    snapshot->policies = policies_;
  }
}

int64_t RunFeed::Send(lcmt_operator_command command) {
  const int64_t id = std::max(NowMicros(), last_id_ + 1);
  last_id_ = id;
  command.id = id;
  command.nvalues = static_cast<int32_t>(command.values.size());
  AgentCommand c;
  switch (FromOperatorMessage(command, &c)) {
    case OperatorRequest::kAgent:
      agent_.Submit(c);
      break;
    case OperatorRequest::kPause:
    case OperatorRequest::kResume: {
      const bool pause = command.kind == lcmt_operator_command::PAUSE;
      agent_.SetPaused(pause);
      local_answer_ = true;
      local_accepted_ = true;
      local_id_ = id;
      local_message_ = pause ? "paused" : "resumed";
      break;
    }
    case OperatorRequest::kUnknown:
      local_answer_ = true;
      local_accepted_ = false;
      local_id_ = id;
      local_message_ = UnknownKindMessage(command);
      break;
  }
  return id;
}

}  // namespace hmpc
