// `hmpc bench plan`: planner timing on the standing humanoid from a fixed set of states.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "runtime/cli/commands.h"
#include "runtime/cli/planner_flags.h"
#include "runtime/cli/robot_catalog.h"
#include "runtime/cli/usage_error.h"
#include "runtime/model/planning_dynamics.h"
#include "runtime/sim/closed_loop.h"
#include "runtime/sim/closed_loop_system.h"
#include "runtime/cli/behavior_selection.h"
#include "runtime/cli/scenario_catalog.h"
#include "runtime/sim/run_builder.h"
#include "runtime/util/json_writer.h"
#include "runtime/util/statistics.h"

namespace hmpc {
namespace {

using Clock = std::chrono::steady_clock;

double Microseconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

JsonObject Spread(const std::vector<double>& v) {
  JsonObject o;
  o.Add("median", Median(v)).Add("p10", Quantile(v, 0.1)).Add("p90", Quantile(v, 0.9));
  return o;
}

// The standing scenario as the benchmark plans it: the robot's default planner settings (the flags go over
// them), so that `bench plan` measures the planner itself, not the scenario's tuning.
std::optional<Scenario> BenchmarkScenario(std::string* error) {
  std::optional<Scenario> scenario = FindScenario("stand", error);
  if (scenario) scenario->planning = PlannerSettings();
  return scenario;
}

// States of a deterministic lockstep run of the standing humanoid (seed 1, one 40 N push), one every 50 ms:
// the fixed set the benchmark plans from. `lowest` receives the lowest torso height of that run.
std::vector<State> BenchmarkStates(const Scenario& scenario, const BehaviorLibrary& library,
                                   const std::string& robot_model, double* lowest, std::string* error) {
  RunRequest request;
  request.seed = 1;
  request.robot_model = robot_model;
  Push push;
  push.force = 40;
  push.time = 0.5;
  push.dx = 0.6;
  push.dy = 0.8;
  request.pushes = std::vector<Push>{push};
  std::unique_ptr<Run> run = BuildRun(scenario, library, request, error);
  if (!run) return {};
  SimulatedRobot& robot = *run->system->robot;
  std::vector<State> states;
  ClosedLoopOptions loop = run->loop;
  loop.seconds = 0.05;
  *lowest = robot.TorsoHeight();
  for (int i = 0; i < 40; i++) {
    loop.warmup_iterations = i == 0 ? kWarmupIterations : 0;
    const ClosedLoopResult r = RunClosedLoop(*run->system->agent, robot, loop, nullptr);
    *lowest = std::min(*lowest, r.min_torso_height);
    State s;
    s.Allocate(robot.model());
    robot.ReadState(&s);
    states.push_back(s);
  }
  return states;
}

}  // namespace

int BenchCommand(const std::vector<std::string>& args) {
  ArgumentCursor cursor(args, "bench");
  if (cursor.done()) throw UsageError("bench: name a benchmark (valid: plan, fidelity, estimate)");
  const std::string what = cursor.Next();
  if (what == "fidelity") return BenchFidelityCommand(std::vector<std::string>(args.begin() + 1, args.end()));
  if (what == "estimate") return BenchEstimateCommand(std::vector<std::string>(args.begin() + 1, args.end()));
  if (what != "plan") throw UsageError("bench: unknown benchmark '" + what + "' (valid: plan, fidelity, estimate)");
  std::string robot_model;
  bool json = false;
  int passes = 5;
  std::string scenario;
  double seconds = 3;
  PlannerFlagValues planner_flags;
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (planner_flags.Parse(a, cursor)) continue;
    if (a == "--scenario") {
      scenario = cursor.Value(a);
    } else if (a == "--seconds") {
      seconds = cursor.Number(a, 0.5, 1e4);
    } else if (a == "--passes") {
      passes = cursor.Integer(a, 1, 1000);
    } else if (a == "--json") {
      json = true;
    } else if (a == "--model") {
      robot_model = cursor.Value(a);
    } else {
      std::vector<std::string> valid = PlannerFlags();
      valid.insert(valid.end(), {"--passes", "--json", "--model", "--scenario", "--seconds"});
      cursor.Unknown(a, valid);
    }
  }
  if (!scenario.empty()) return BenchScenarioCommand(scenario, planner_flags, seconds, json);

  std::string error;
  // The states come from the default planner so that every configuration plans from the same ones.
  double lowest = 0;
  const std::optional<Scenario> standing = BenchmarkScenario(&error);
  const SelectedBehaviors behaviors = SelectBehaviors("stand", "", &error);
  if (!standing || !behaviors.library) {
    std::fprintf(stderr, "hmpc: error: %s\n", error.c_str());
    return 1;
  }
  const std::vector<State> states = BenchmarkStates(*standing, *behaviors.library, robot_model, &lowest, &error);
  if (states.empty()) {
    std::fprintf(stderr, "hmpc: error: %s\n", error.c_str());
    return 1;
  }
  RunRequest request;
  request.planner = planner_flags.settings();
  request.robot_model = robot_model;
  if (!FindLibraryRobot(*behaviors.library, planner_flags.robot_description(), &request.robot_description, &error)) {
    std::fprintf(stderr, "hmpc: error: %s\n", error.c_str());
    return 1;
  }
  std::unique_ptr<Run> run = BuildRun(*standing, *behaviors.library, request, &error);
  if (!run) {
    std::fprintf(stderr, "hmpc: error: %s\n", error.c_str());
    return 1;
  }
  ClosedLoopSystem* system = run->system.get();
  MpcAgent& agent = *system->agent;
  const IlqgPlanner& planner = agent.planner();
  const int threads = planner.threads();

  // Warm up on the first state, then one MPC iteration per state, in order, for every pass.
  agent.PublishState(states[0]);
  for (int i = 0; i < kWarmupIterations; i++) agent.PlanIteration();
  agent.TakeIterationRecords();  // the warm-up's
  std::vector<double> fd_floor;
  for (int pass = 0; pass < passes; pass++) {
    for (const State& s : states) {
      agent.PublishState(s);
      agent.PlanIteration();
      agent.PublishPolicy();
    }
    fd_floor.push_back(agent.BareFiniteDifferenceMs() / threads);
  }
  const std::vector<IterationRecord> records = agent.TakeIterationRecords();
  std::vector<double> total, rollout, derivatives, backward, line_search;
  int improved = 0;
  double sweeps = 0, line_search_rollouts = 0;
  for (size_t i = 0; i < records.size(); i++) {
    const IterationReport& r = records[i].report;
    total.push_back(r.total_ms);
    rollout.push_back(r.rollout_ms);
    derivatives.push_back(r.derivatives_ms);
    backward.push_back(r.backward_ms);
    line_search.push_back(r.line_search_ms);
    improved += r.improved;
    sweeps += r.sweeps;
    line_search_rollouts += r.line_search_rollouts;
  }
  const double per_iteration = total.empty() ? 1.0 : static_cast<double>(total.size());

  // mj_step on the simulated robot's model and on the planning model (first knot step), standing.
  const mjModel* sim_model = system->robot->model();
  UniqueData d(mj_makeData(sim_model));
  std::vector<double> step_us;
  for (int batch = 0; batch < 20; batch++) {
    states[0].ToData(d.get());
    mj_forward(sim_model, d.get());
    const auto t0 = Clock::now();
    for (int k = 0; k < 100; k++) mj_step(sim_model, d.get());
    step_us.push_back(Microseconds(t0, Clock::now()) / 100);
  }
  UniqueModel plan_model = CopyModel(system->planning_model.get());
  plan_model->opt.timestep = planner.steps()[0];
  UniqueData pd(mj_makeData(plan_model.get()));
  std::vector<double> plan_step_us;
  for (int batch = 0; batch < 20; batch++) {
    states[0].ToData(pd.get());
    const auto t0 = Clock::now();
    for (int k = 0; k < 10; k++) PlanningStep(plan_model.get(), pd.get());
    plan_step_us.push_back(Microseconds(t0, Clock::now()) / 10);
  }

  // One policy evaluation, as the 1 kHz path does it.
  std::vector<double> ctrl(sim_model->nu);
  std::vector<double> eval_us;
  for (int batch = 0; batch < 50; batch++) {
    const State& s = states[batch % states.size()];
    const auto t0 = Clock::now();
    for (int k = 0; k < 200; k++) agent.ComputeControl(s, ctrl.data());
    eval_us.push_back(Microseconds(t0, Clock::now()) / 200);
  }

  const double peak = PeakRssMb();
  if (json) {
    JsonObject phases;
    phases.Add("rollout_ms", Median(rollout))
        .Add("derivatives_ms", Median(derivatives))
        .Add("backward_ms", Median(backward))
        .Add("line_search_ms", Median(line_search));
    JsonObject o;
    o.Add("threads", threads)
        .Add("knots", run->planner.schedule.knots)
        .Add("horizon_s", run->planner.schedule.horizon)
        .Add("iterations", static_cast<int>(total.size()))
        .Add("improved_fraction", total.empty() ? 0.0 : static_cast<double>(improved) / total.size())
        .Add("sweeps_per_iteration", sweeps / per_iteration)
        .Add("line_search_rollouts_per_iteration", line_search_rollouts / per_iteration)
        .Add("iteration_ms", Spread(total))
        .Add("phase_median_ms", phases)
        .Add("derivatives_ms", Spread(derivatives))
        .Add("fd_knots", planner.differentiated_knots())
        .Add("fd_floor_ms", Median(fd_floor))
        .Add("derivatives_over_fd_floor", Median(derivatives) / Median(fd_floor))
        .Add("mj_step_us", Median(step_us))
        .Add("planning_mj_step_us", Median(plan_step_us))
        .Add("policy_eval_us", Median(eval_us))
        .Add("peak_rss_mb", peak)
        .Add("states_lowest_torso_m", lowest);
    std::printf("%s\n", o.str().c_str());
  } else {
    std::printf("hmpc bench plan: %d threads, %d knots over %.2f s, %zu iterations from %zu states\n", threads,
                run->planner.schedule.knots, run->planner.schedule.horizon, total.size(), states.size());
    std::printf("  iteration      median %6.2f ms  p10 %6.2f  p90 %6.2f\n", Median(total), Quantile(total, 0.1),
                Quantile(total, 0.9));
    std::printf("  rollout        median %6.2f ms\n", Median(rollout));
    std::printf("  derivatives    median %6.2f ms  (finite differences at %d of %d knots; fd floor %.2f ms, ratio %.2f)\n",
                Median(derivatives), planner.differentiated_knots(), run->planner.schedule.knots, Median(fd_floor),
                Median(derivatives) / Median(fd_floor));
    std::printf("  backward pass  median %6.2f ms\n", Median(backward));
    std::printf("  line search    median %6.2f ms  (%.1f sweeps, %.1f rollouts per iteration)\n", Median(line_search),
                sweeps / per_iteration, line_search_rollouts / per_iteration);
    std::printf("  improved       %d of %zu iterations\n", improved, total.size());
    std::printf("  mj_step        %6.1f us (robot, 1 kHz)   %6.1f us (planning model, first knot)\n",
                Median(step_us), Median(plan_step_us));
    std::printf("  policy eval    %6.2f us\n", Median(eval_us));
    std::printf("  peak RSS       %6.1f MB\n", peak);
    std::printf("  states         %zu from a lockstep run whose lowest torso height was %.3f m\n", states.size(), lowest);
  }
  return 0;
}

}  // namespace hmpc
