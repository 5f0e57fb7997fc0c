// `hmpc plan`: the MPC planner process. Plans from the newest robot state it receives, publishes a policy and a
// status after every iteration, and applies the operator's commands (acknowledged or refused in the status).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "hmpc/lcmt_heartbeat.hpp"
#include "hmpc/lcmt_operator_command.hpp"
#include "hmpc/lcmt_planner_status.hpp"
#include "hmpc/lcmt_policy.hpp"
#include "hmpc/lcmt_robot_state.hpp"
#include "runtime/cli/behavior_selection.h"
#include "runtime/cli/commands.h"
#include "runtime/cli/planner_flags.h"
#include "runtime/cli/robot_catalog.h"
#include "runtime/cli/usage_error.h"
#include "runtime/cost/residual_sensor.h"
#include "runtime/lcm/planner_settings_message.h"
#include "runtime/lcm/planner_status_message.h"
#include "runtime/lcm/policy_message.h"
#include "runtime/lcm/state_message.h"
#include "runtime/agent/command_schedule.h"
#include "runtime/cli/scenario_catalog.h"
#include "runtime/lcm/operator_command_message.h"
#include "runtime/sim/run_builder.h"
#include "runtime/system/lcm_process.h"
#include "runtime/system/lcm_transport.h"

namespace hmpc {
namespace {

// Messages in, on the LCM thread.
class PlannerInbox {
 public:
  PlannerInbox(const mjModel* m, MpcAgent* agent) : model_(m), agent_(agent) { state_.Allocate(m); }

  void OnState(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    if (!Decode(rbuf, &msg_)) {
      malformed_++;
      return;
    }
    std::string why;
    if (!StateFromMessage(msg_, model_, &state_, &why)) {
      refused_++;
      std::lock_guard<std::mutex> lock(mutex_);
      last_refusal_ = why;
      return;
    }
    agent_->PublishState(state_);
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = state_;
    have_state_ = true;
  }

  void OnCommand(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    lcmt_operator_command c{};  // generated LCM types leave members unset
    if (!Decode(rbuf, &c)) {
      malformed_++;
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    AgentCommand a;
    switch (FromOperatorMessage(c, &a)) {
      case OperatorRequest::kPause:
      case OperatorRequest::kResume:
        paused_ = c.kind == lcmt_operator_command::PAUSE;
        local_results_.push_back({static_cast<unsigned long>(c.id), true, paused_ ? "paused" : "resumed", 0});
        return;
      case OperatorRequest::kUnknown:
        local_results_.push_back({static_cast<unsigned long>(c.id), false, UnknownKindMessage(c), 0});
        return;
      case OperatorRequest::kAgent: agent_->Submit(a); return;
    }
  }

  bool paused() {
    std::lock_guard<std::mutex> lock(mutex_);
    return paused_;
  }
  bool Latest(State* out) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (have_state_) *out = latest_;
    return have_state_;
  }
  std::vector<CommandResult> TakeLocalResults() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<CommandResult> out;
    out.swap(local_results_);
    return out;
  }
  long malformed() const { return malformed_.load(); }
  long refused() const { return refused_.load(); }
  /// Why the last refused state was refused ("" before any).
  std::string last_refusal() {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_refusal_;
  }

 private:
  const mjModel* model_;
  MpcAgent* agent_;
  lcmt_robot_state msg_{};  // generated LCM types leave members unset
  State state_;
  std::mutex mutex_;
  State latest_;
  bool have_state_ = false;
  bool paused_ = false;
  std::vector<CommandResult> local_results_;
  std::string last_refusal_;
  std::atomic<long> malformed_{0}, refused_{0};
};

}  // namespace

int RunPlan(const std::vector<std::string>& args, lcm::LCM* shared, const StopToken& stop) {
  ArgumentCursor cursor(args, "plan");
  std::string url, scenario_name = "stand", behaviors_file, start_cost;
  std::string robot_model;
  PlannerFlagValues planner_flags;
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (a == "--url") {
      url = cursor.Value(a);
    } else if (a == "--scenario") {
      scenario_name = cursor.Value(a);
    } else if (a == "--behaviors") {
      behaviors_file = cursor.Value(a);
    } else if (a == "--cost") {
      start_cost = cursor.Value(a);
    } else if (planner_flags.Parse(a, cursor)) {
      continue;
    } else if (a == "--model") {
      robot_model = cursor.Value(a);
    } else {
      std::vector<std::string> valid = PlannerFlags();
      valid.insert(valid.end(), {"--url", "--scenario", "--behaviors", "--cost", "--model"});
      cursor.Unknown(a, valid);
    }
  }
  std::string error;
  const std::optional<Scenario> scenario = FindScenario(scenario_name, &error);
  if (!scenario) throw UsageError("plan: " + error);
  const SelectedBehaviors behaviors = SelectBehaviors(scenario->behavior, behaviors_file, &error);
  if (!behaviors.library) {
    std::fprintf(stderr, "hmpc plan: error: %s\n", error.c_str());
    return 1;
  }
  const BehaviorLibrary& library = *behaviors.library;
  // The planner alone: the robot is another process's.
  RunRequest request;
  request.planner = planner_flags.settings();
  request.start_cost = start_cost;
  request.robot_model = robot_model;
  request.with_robot = false;
  if (!FindLibraryRobot(library, planner_flags.robot_description(), &request.robot_description, &error)) {
    std::fprintf(stderr, "hmpc plan: error: %s\n", error.c_str());
    return 1;
  }
  std::unique_ptr<Run> run = BuildRun(*scenario, library, request, &error);
  if (!run) {
    std::fprintf(stderr, "hmpc plan: error: %s\n", error.c_str());
    return 1;
  }
  MpcAgent& agent = *run->system->agent;
  const mjModel* m = run->system->planning_model.get();
  // The scenario's commands, timed from the first robot state.
  std::optional<CommandSchedule> schedule;

  std::unique_ptr<LcmEndpoint> endpoint = LcmEndpoint::Open(shared, url, &error);
  if (!endpoint) {
    std::fprintf(stderr, "hmpc plan: error: %s\n", error.c_str());
    return 1;
  }
  lcm::LCM* lcm = &endpoint->lcm();
  PlannerInbox inbox(m, &agent);
  endpoint->Subscribe(kStateChannel, &PlannerInbox::OnState, &inbox);
  endpoint->Subscribe(kCommandChannel, &PlannerInbox::OnCommand, &inbox);
  endpoint->StartHandling();
  const IlqgOptions& po = run->planner;
  std::printf("hmpc plan: behaviors %s (hash %s), scenario %s, %d threads, %d knots over %g s, %s\n",
              library.name.c_str(), library.content_hash.c_str(), scenario->name.c_str(), agent.planner().threads(),
              po.schedule.knots, po.schedule.horizon, DescribeTuning(po).c_str());
  const std::string cost_substeps = DescribeCostSubsteps(agent.planner(), library);
  if (!cost_substeps.empty()) std::printf("hmpc plan: costs with a substep of their own: %s\n", cost_substeps.c_str());
  std::fflush(stdout);

  // Per-term costs at the planned-from state, from the library's residual function on a data of our own.
  std::vector<int> ids;
  if (!ResolveObjects(m, library, &ids, &error)) {
    std::fprintf(stderr, "hmpc plan: error: %s\n", error.c_str());
    return 1;
  }
  UniqueData scratch(mj_makeData(m));
  std::vector<double> residual(library.residual_dim);

  lcmt_policy policy_msg{};  // generated LCM types leave members unset
  lcmt_planner_status status{};  // generated LCM types leave members unset
  FillPlannerSettings(agent.planner().options(), run->planning_model.contacts, agent.planner().threads(), &status);
  status.scenario = scenario_name;  // as given: a built-in name or a scenario file, which replay reads again
  lcmt_heartbeat heartbeat{};  // generated LCM types leave members unset
  heartbeat.process = "plan";
  heartbeat.pid = static_cast<int32_t>(getpid());
  State from;
  from.Allocate(m);
  std::vector<double> last_parameters = agent.Parameters();
  // A policy's sequence is the wall clock when it is published, in microseconds (and at least one more than the
  // last): a restarted planner's policies are newer than its predecessor's, and a delayed policy is older than
  // the ones that follow it (a controller refuses older ones).
  int64_t last_sequence = 0;
  int64_t parameter_version = 0;
  long iterations = 0;
  auto next_heartbeat = std::chrono::steady_clock::now();
  auto next_paused_status = next_heartbeat;
  // An operator command's answer: printed (flushed: a planner killed later must not lose it from a log's
  // buffer), and published on the status channel with the latest status.
  auto answer = [&](const CommandResult& r) {
    std::printf("hmpc plan: command %lu %s: %s\n", r.id, r.accepted ? "accepted" : "REFUSED", r.message.c_str());
    std::fflush(stdout);
    status.command_id = static_cast<int64_t>(r.id);
    status.command_accepted = r.accepted;
    status.command_message = r.message;
    status.paused = inbox.paused();
    status.utime = NowMicros();
    lcm->publish(kStatusChannel, &status);
  };
  while (!stop.stop_requested()) {
    // What the inbox answers itself (pause, resume, an unknown kind) is answered at once, not after the next
    // iteration, which a slow plan (a fallen robot's contacts) may take long to finish.
    for (const CommandResult& r : inbox.TakeLocalResults()) answer(r);
    if (inbox.paused() || !inbox.Latest(&from)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      // Paused, the planner still says so five times a second.
      const auto now = std::chrono::steady_clock::now();
      if (inbox.paused() && now >= next_paused_status) {
        next_paused_status = now + std::chrono::milliseconds(200);
        status.paused = true;
        status.utime = NowMicros();
        lcm->publish(kStatusChannel, &status);
      }
      continue;
    }
    if (!schedule) schedule.emplace(run->loop.commands, from.time);
    schedule->SubmitDue(from.time, agent);
    if (!agent.PlanIteration()) continue;
    iterations++;
    // The first iterations only warm the planner up (as the in-process loop does before its clock starts):
    // their policies, planned from scratch, are not worth following; the controller holds meanwhile.
    if (iterations <= kWarmupIterations) continue;
    const IterationRecord record = agent.LastIteration();
    if (!record.report.non_finite.empty()) {
      // No policy came of it (the controller keeps the last good one); said once, as the later ones repeat it.
      if (agent.non_finite_count() == 1) {
        std::printf("hmpc plan: error: an iteration met a value that is not finite and made no policy: %s\n",
                    record.report.non_finite.c_str());
        std::fflush(stdout);
      }
      continue;
    }
    const std::vector<double> parameters = agent.Parameters();
    if (parameters != last_parameters) {
      parameter_version++;
      last_parameters = parameters;
    }
    const CostDefinition& cost = library.costs[record.cost_index];
    // The estimate the iteration planned from; the plan itself starts at the policy's first knot, that state
    // rolled ahead by the lead (time[0] - plan_time), which is how hmpc replay reproduces it.
    from = agent.planning_state();
    FillPolicyMessage(agent.planner().policy(), from, {library.content_hash, parameter_version, cost.name},
                      NowMicros(), &policy_msg);
    policy_msg.plan_time = record.plan_time;
    last_sequence = std::max(last_sequence + 1, NowMicros());
    policy_msg.sequence = last_sequence;
    lcm->publish(kPolicyChannel, &policy_msg);

    // The status: the iteration, the terms of the active cost at the planned-from state, the last switch and
    // the operator's commands.
    from.ToData(scratch.get());
    mj_forward(m, scratch.get());
    ResidualContext context;
    context.cost_index = record.cost_index;
    context.time_in_cost = agent.TimeInCost(from.time);
    context.parameters = parameters.data();
    context.ids = ids.data();
    library.residual(m, scratch.get(), context, residual.data());
    FillIterationStatus(agent, record, &status);
    for (size_t k = 0; k < cost.terms.size(); k++) {
      const TermDefinition& t = cost.terms[k];
      status.term_cost[k] = status.term_weight[k] * NormValue(t.norm, residual.data() + t.residual_offset, t.dim);
    }
    status.utime = NowMicros();
    status.policy_sequence = last_sequence;
    status.paused = false;
    // The policy's age when it leaves: the newest state's time minus the time it was planned from.
    State newest = from;
    inbox.Latest(&newest);
    status.policy_lag_ms = 1000 * (newest.time - record.plan_time);
    // The controller runs in another process: this age is the lag the next iteration plans ahead by.
    agent.ReportPolicyLag(newest.time - record.plan_time);
    for (const CostSwitch& s : agent.TakeSwitches()) {
      std::printf("hmpc plan: t=%.2f switch %s -> %s (%s)\n", s.time, library.costs[s.from].name.c_str(),
                  library.costs[s.to].name.c_str(), s.reason.c_str());
    }
    const std::vector<CommandResult> results = agent.TakeCommandResults();
    for (const CommandResult& r : results) answer(r);
    if (results.empty()) lcm->publish(kStatusChannel, &status);

    const auto now = std::chrono::steady_clock::now();
    if (now >= next_heartbeat) {
      next_heartbeat = now + std::chrono::seconds(1);
      char line[200];
      const std::string refusal = inbox.last_refusal();
      std::snprintf(line, sizeof(line), "t=%.2f %s cost=%.3f iteration=%.1f ms, %ld iterations, %ld malformed, %ld refused states%s%s",
                    record.plan_time, cost.name.c_str(), record.report.cost_after, record.report.total_ms, iterations,
                    inbox.malformed(), inbox.refused(), refusal.empty() ? "" : " (last: ",
                    refusal.empty() ? "" : (refusal.substr(0, 80) + ")").c_str());
      heartbeat.utime = NowMicros();
      heartbeat.sequence++;
      heartbeat.status = line;
      lcm->publish(kHeartbeatChannel, &heartbeat);
      std::printf("hmpc plan: %s\n", line);
      std::fflush(stdout);
    }
  }
  endpoint.reset();  // no handler runs after this
  std::printf("hmpc plan: stopped after %ld iterations\n", iterations);
  return 0;
}

int PlanCommand(const std::vector<std::string>& args) { return RunPlan(args, nullptr, StopToken()); }

}  // namespace hmpc
