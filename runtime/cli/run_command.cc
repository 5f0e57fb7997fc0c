// `hmpc run SCENARIO`: the closed loop in simulation.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "runtime/cli/behavior_selection.h"
#include "runtime/cli/commands.h"
#include "runtime/cli/usage_error.h"
#include "runtime/sim/closed_loop.h"
#include "runtime/sim/closed_loop_system.h"
#include "runtime/util/json_writer.h"
#include "runtime/util/statistics.h"

namespace hmpc {
namespace {

JsonObject Summary(const std::vector<double>& values) {
  JsonObject o;
  o.Add("median", Median(values)).Add("p90", Quantile(values, 0.9));
  return o;
}

// The pushes of the default schedule: the size the standing cost survives from every direction in lockstep
// (see BENCHMARKS.md); larger ones are given with --push.
constexpr double kDefaultPushForce = 50;

}  // namespace

int RunCommand(const std::vector<std::string>& args) {
  ArgumentCursor cursor(args, "run");
  if (cursor.done()) throw UsageError("run: name a scenario (valid: stand)");
  const std::string scenario = cursor.Next();
  if (scenario != "stand") throw UsageError("run: unknown scenario '" + scenario + "' (valid: stand)");

  ClosedLoopOptions loop;
  ClosedLoopSystemOptions system_options;
  unsigned seed = 0;
  bool json = false;
  bool no_pushes = false;
  std::string behaviors_file, start_cost;
  std::vector<Push> pushes;
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (a == "--lockstep") {
      loop.mode = ClosedLoopOptions::Mode::kLockstep;
    } else if (a == "--realtime") {
      loop.mode = ClosedLoopOptions::Mode::kRealtime;
    } else if (a == "--seconds") {
      loop.seconds = cursor.Number(a, 0.001, 1e6);
    } else if (a == "--seed") {
      seed = static_cast<unsigned>(cursor.Integer(a, 0, 1 << 30));
    } else if (a == "--push") {
      Push p;
      std::string why;
      if (!ParsePush(cursor.Value(a), &p, &why)) throw UsageError("run: " + why);
      pushes.push_back(p);
    } else if (a == "--no-push") {
      no_pushes = true;
    } else if (a == "--json") {
      json = true;
    } else if (a == "--threads") {
      system_options.planner.threads = cursor.Integer(a, 1, 256);
    } else if (a == "--plan-ms") {
      const std::string v = cursor.Value(a);
      if (v == "measured") {
        loop.measured_plan_time = true;
      } else {
        char* end = nullptr;
        const double ms = std::strtod(v.c_str(), &end);
        if (v.empty() || *end != '\0' || !(ms >= 1 && ms <= 1000)) {
          throw UsageError("run: --plan-ms expects milliseconds in [1, 1000] or 'measured', got '" + v + "'");
        }
        loop.lockstep_plan_time = ms / 1000;
      }
    } else if (a == "--model") {
      system_options.robot_model = cursor.Value(a);
    } else if (a == "--behaviors") {
      behaviors_file = cursor.Value(a);
    } else if (a == "--cost") {
      start_cost = cursor.Value(a);
    } else {
      cursor.Unknown(a, {"--lockstep", "--realtime", "--seconds", "--seed", "--push", "--no-push", "--json",
                         "--threads", "--plan-ms", "--model", "--behaviors", "--cost"});
    }
  }
  if (pushes.empty() && !no_pushes) pushes = DefaultPushSchedule(loop.seconds, kDefaultPushForce, seed);
  if (no_pushes) pushes.clear();

  std::string error;
  const SelectedBehaviors behaviors = SelectBehaviors(scenario, behaviors_file, &error);
  if (!behaviors.library) {
    std::fprintf(stderr, "hmpc: error: %s\n", error.c_str());
    return 1;
  }
  const BehaviorLibrary& library = *behaviors.library;
  if (!start_cost.empty() && library.CostIndex(start_cost) < 0) {
    std::string costs;
    for (const CostDefinition& c : library.costs) costs += (costs.empty() ? "" : ", ") + c.name;
    throw UsageError("run: --cost: library '" + library.name + "' has no cost '" + start_cost + "' (valid: " + costs + ")");
  }
  std::unique_ptr<ClosedLoopSystem> system = BuildClosedLoopSystem(library, system_options, &error);
  if (!system) {
    std::fprintf(stderr, "hmpc: error: %s\n", error.c_str());
    return 1;
  }
  if (!start_cost.empty()) {
    AgentCommand command;
    command.kind = AgentCommand::Kind::kSwitchCost;
    command.cost = start_cost;
    system->agent->Submit(command);
  }
  system->robot->ResetStanding(seed);
  system->robot->SetPushes(pushes);

  FILE* out = json ? stderr : stdout;
  std::fprintf(out, "hmpc run %s: behaviors %s (%s, hash %s)\n", scenario.c_str(), library.name.c_str(),
               library.source.c_str(), library.content_hash.c_str());
  std::fprintf(out, "hmpc run %s: %s mode, %.1f s, seed %u, %d planner threads, %d knots over %.2f s, model %s\n",
               scenario.c_str(), loop.mode == ClosedLoopOptions::Mode::kLockstep ? "lockstep" : "realtime",
               loop.seconds, seed, system->agent->planner().threads(), system_options.planner.schedule.knots,
               system_options.planner.schedule.horizon, system->robot_path.c_str());
  for (const Push& p : pushes) {
    const double n = std::hypot(p.dx, p.dy);
    std::fprintf(out, "  push scheduled: %.0f N for %.2f s at t=%.2f s toward (%.2f, %.2f)\n", p.force, p.duration,
                 p.time, p.dx / n, p.dy / n);
  }
  size_t next_push = 0;
  const ClosedLoopResult result = RunClosedLoop(*system->agent, *system->robot, loop, [&](const ClosedLoopProgress& p) {
    std::string events;
    while (next_push < pushes.size() && pushes[next_push].time <= p.sim_time + 5e-4) {  // half a physics step
      char buffer[96];
      std::snprintf(buffer, sizeof(buffer), "  <- pushed %.0f N at t=%.2f s", pushes[next_push].force,
                    pushes[next_push].time);
      events += buffer;
      next_push++;
    }
    std::fprintf(out, "t=%6.2f s  cost=%9.4f  lag=%5.1f ms  iteration=%5.1f ms  torso=%.3f m  [%s]%s\n",
                 p.sim_time, p.cost, p.policy_lag_ms, p.iteration_ms, p.torso_height, p.active_cost.c_str(),
                 events.c_str());
    std::fflush(out);
  });

  std::fprintf(out, "%s after %.2f s sim (%.2f s wall): %d iterations, iteration median %.1f ms, lag median %.1f ms, "
               "lowest torso %.3f m\n",
               result.fell ? "FELL" : "stood", result.sim_seconds, result.wall_seconds, result.iterations,
               Median(result.iteration_ms), Median(result.policy_lag_ms), result.min_torso_height);
  if (json) {
    std::vector<std::string> push_list;
    for (const Push& p : pushes) {
      JsonObject o;
      o.Add("force_n", p.force).Add("time_s", p.time).Add("duration_s", p.duration).Add("dx", p.dx).Add("dy", p.dy);
      push_list.push_back(o.str());
    }
    JsonObject o;
    o.Add("scenario", scenario)
        .Add("mode", loop.mode == ClosedLoopOptions::Mode::kLockstep ? "lockstep" : "realtime")
        .Add("seed", static_cast<int>(seed))
        .Add("fell", result.fell)
        .Add("fall_height_m", loop.fall_height)
        .Add("diverged", result.diverged)
        .Add("sim_seconds", result.sim_seconds)
        .Add("wall_seconds", result.wall_seconds)
        .Add("realtime_factor", result.wall_seconds > 0 ? result.sim_seconds / result.wall_seconds : 0.0)
        .Add("iterations", result.iterations)
        .Add("iteration_ms", Summary(result.iteration_ms))
        .Add("policy_lag_ms", Summary(result.policy_lag_ms))
        .Add("min_torso_height", result.min_torso_height)
        .AddRaw("pushes", push_list);
    std::printf("%s\n", o.str().c_str());
  }
  return result.fell || result.diverged ? 3 : 0;
}

}  // namespace hmpc
