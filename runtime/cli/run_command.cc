// `hmpc run SCENARIO`: the closed loop in simulation.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <optional>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "runtime/agent/command_check.h"
#include "runtime/cli/behavior_selection.h"
#include "runtime/cli/commands.h"
#include "runtime/cli/estimator_flags.h"
#include "runtime/cli/planner_flags.h"
#include "runtime/cli/robot_catalog.h"
#include "runtime/cli/usage_error.h"
#include "runtime/cli/video_flags.h"
#include "runtime/cli/view_flags.h"
#include "runtime/sim/closed_loop.h"
#include "runtime/cli/scenario_catalog.h"
#include "runtime/sim/run_builder.h"
#include "runtime/sim/state_trace.h"
#include "runtime/view/operator_window.h"
#include "runtime/view/run_feed.h"
#include "runtime/view/video.h"
#include "runtime/view/video_encoder.h"
#include "runtime/util/json_writer.h"
#include "runtime/util/keep_up_report.h"
#include "runtime/util/statistics.h"

namespace hmpc {
namespace {

JsonObject Summary(const std::vector<double>& values) {
  JsonObject o;
  o.Add("median", Median(values)).Add("p90", Quantile(values, 0.9));
  return o;
}

// One operator command as people read it: "set look_target 0 5 1.4", "weight stand.face_look_at 1", "switch walk".
std::string Describe(const AgentCommand& c) {
  std::string text;
  switch (c.kind) {
    case AgentCommand::Kind::kSwitchCost: return "switch " + c.cost;
    case AgentCommand::Kind::kSetWeight: text = "weight " + c.cost + "." + c.term; break;
    case AgentCommand::Kind::kSetParameter: text = "set " + c.parameter; break;
  }
  for (double v : c.values) text += " " + JsonNumber(v);
  return text;
}

// `hmpc run --list`: every built-in scenario with its file and description.
void ListScenarios() {
  std::fputs(FormatScenarioList("", true).c_str(), stdout);
  if (!BuiltinScenarioErrors().empty()) std::fprintf(stderr, "%s", BuiltinScenarioErrors().c_str());
}

}  // namespace

int RunCommand(const std::vector<std::string>& given) {
  // `hmpc run --behaviors LIB.so ...` without a scenario runs one's own library in the neutral scenario.
  std::vector<std::string> args = given;
  const bool flag_first = !args.empty() && args[0].rfind("--", 0) == 0 && args[0] != "--list";
  if (flag_first && std::find(args.begin(), args.end(), "--behaviors") != args.end()) {
    args.insert(args.begin(), "free");
  }
  ArgumentCursor cursor(args, "run");
  if (cursor.done() || (flag_first && args[0] != "free")) {
    throw UsageError("run: name a scenario before the flags (valid: " + BuiltinScenarioNames() +
                     ", or FILE.yaml; without one, --behaviors LIB.so runs 'free')");
  }
  const std::string scenario = cursor.Next();
  if (scenario == "--list") {
    if (!cursor.done()) throw UsageError("run: --list takes no other argument");
    ListScenarios();
    return 0;
  }
  std::string error;
  const std::optional<Scenario> setup = FindScenario(scenario, &error);
  if (!setup) {
    // A file's errors are the user's spec errors (exit 1, as check's); an unknown name is bad usage.
    if (scenario.find('/') != std::string::npos || scenario.find(".y") != std::string::npos) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
    throw UsageError("run: " + error);
  }

  RunRequest request;
  bool json = false;
  bool no_pushes = false;
  std::string behaviors_file, trace_file;
  VideoOptions video;
  bool with_view = false;
  bool estimate = false;  // the planner and controller see the simulator's truth unless --estimate
  bool shadow_estimate = false;  // --shadow-estimate: the estimator beside the truth, measured, not used
  EstimatorFlagValues estimator_flags;  // the estimator's own settings (--contact-velocity-noise, ...)
  std::string estimator_flag;           // the last of them given, for the error when there is no estimator
  bool view_flag_given = false;
  ViewFlagValues view;
  std::vector<Push> pushes;
  double progress_interval = ClosedLoopOptions().progress_interval;
  std::optional<double> plan_ms;
  PlannerFlagValues planner_flags;
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (planner_flags.Parse(a, cursor) || ParseVideoFlag(a, cursor, &video)) continue;
    if (ParseViewFlag(a, cursor, "view-", &view)) {
      view_flag_given = true;
      continue;
    }
    if (a == "--view") {
      with_view = true;
    } else if (a == "--lockstep") {
      request.mode = ClosedLoopOptions::Mode::kLockstep;
    } else if (a == "--realtime") {
      request.mode = ClosedLoopOptions::Mode::kRealtime;
    } else if (a == "--seconds") {
      request.seconds = cursor.Number(a, 0.001, 1e6);
    } else if (a == "--seed") {
      request.seed = static_cast<unsigned>(cursor.Integer(a, 0, 1 << 30));
    } else if (a == "--push") {
      Push p;
      std::string why;
      if (!ParsePush(cursor.Value(a), &p, &why)) throw UsageError("run: " + why);
      pushes.push_back(p);
    } else if (a == "--no-push") {
      no_pushes = true;
    } else if (a == "--estimate") {
      estimate = true;
    } else if (a == "--true-state") {
      estimate = false;
    } else if (a == "--shadow-estimate") {
      estimate = shadow_estimate = true;
    } else if (estimator_flags.ParseModel(a, cursor)) {
      estimator_flag = a;
    } else if (a == "--json") {
      json = true;
    } else if (a == "--trace") {
      trace_file = cursor.Value(a);
    } else if (a == "--plan-ms") {
      const std::string v = cursor.Value(a);
      if (v == "measured") {
        request.measured_plan_time = true;
      } else {
        char* end = nullptr;
        const double ms = std::strtod(v.c_str(), &end);
        if (v.empty() || *end != '\0' || !(ms >= 1 && ms <= 1000)) {
          throw UsageError("run: --plan-ms expects milliseconds in [1, 1000] or 'measured', got '" + v + "'");
        }
        plan_ms = ms;
      }
    } else if (a == "--progress") {
      progress_interval = cursor.Number(a, 0.01, 1e6);
    } else if (a == "--model") {
      request.robot_model = cursor.Value(a);
    } else if (a == "--behaviors") {
      behaviors_file = cursor.Value(a);
    } else if (a == "--cost") {
      request.start_cost = cursor.Value(a);
    } else if (a == "--weight") {
      // COST.TERM=VALUE (or TERM=VALUE for the starting cost), applied after the scenario's own commands.
      const std::string v = cursor.Value(a);
      const size_t eq = v.find('='), dot = v.find('.');
      char* end = nullptr;
      const double w = eq == std::string::npos ? 0 : std::strtod(v.c_str() + eq + 1, &end);
      if (eq == std::string::npos || !end || *end != '\0' || eq + 1 == v.size()) {
        throw UsageError("run: --weight expects COST.TERM=VALUE or TERM=VALUE, got '" + v + "'");
      }
      AgentCommand c;
      c.kind = AgentCommand::Kind::kSetWeight;
      if (dot != std::string::npos && dot < eq) c.cost = v.substr(0, dot);
      c.term = v.substr(dot != std::string::npos && dot < eq ? dot + 1 : 0, eq - (dot != std::string::npos && dot < eq ? dot + 1 : 0));
      c.values = {w};
      request.commands.push_back(c);
    } else if (a == "--param") {
      // NAME=V1[,V2...]
      const std::string v = cursor.Value(a);
      const size_t eq = v.find('=');
      if (eq == std::string::npos || eq == 0) throw UsageError("run: --param expects NAME=V1[,V2,...], got '" + v + "'");
      AgentCommand c;
      c.kind = AgentCommand::Kind::kSetParameter;
      c.parameter = v.substr(0, eq);
      std::string rest = v.substr(eq + 1);
      while (!rest.empty()) {
        const size_t comma = rest.find(',');
        const std::string item = rest.substr(0, comma);
        char* end = nullptr;
        const double x = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0') throw UsageError("run: --param: '" + item + "' is not a number");
        c.values.push_back(x);
        rest = comma == std::string::npos ? "" : rest.substr(comma + 1);
      }
      if (c.values.empty()) throw UsageError("run: --param expects NAME=V1[,V2,...], got '" + v + "'");
      request.commands.push_back(c);
    } else {
      std::vector<std::string> valid = PlannerFlags();
      valid.insert(valid.end(), {"--lockstep", "--realtime", "--seconds", "--seed", "--push", "--no-push", "--json",
                                 "--plan-ms", "--progress", "--model", "--behaviors", "--cost", "--weight", "--param",
                                 "--trace", "--estimate", "--true-state", "--shadow-estimate"});
      const std::vector<std::string> estimator = EstimatorModelFlags();
      valid.insert(valid.end(), estimator.begin(), estimator.end());
      const std::vector<std::string> video_flags = VideoFlags(), view_flags = ViewFlags("view-");
      valid.insert(valid.end(), video_flags.begin(), video_flags.end());
      valid.push_back("--view");
      valid.insert(valid.end(), view_flags.begin(), view_flags.end());
      cursor.Unknown(a, valid);
    }
  }
  request.planner = planner_flags.settings();
  if (plan_ms) request.planner.lockstep_iteration = *plan_ms / 1000;
  // --push replaces the default schedule and --no-push drops it: together they contradict each other, and
  // dropping the given pushes silently would hide the mistake.
  if (no_pushes && !pushes.empty()) {
    throw UsageError("run: --no-push drops the default pushes and --push replaces them; give one or the other");
  }
  if (no_pushes || !pushes.empty()) request.pushes = pushes;
  if (view_flag_given && !with_view) throw UsageError("run: the --view-* flags shape the window of --view; add --view");

  const SelectedBehaviors behaviors = SelectBehaviors(setup->behavior, behaviors_file, &error);
  if (!behaviors.library) {
    std::fprintf(stderr, "hmpc: error: %s\n", error.c_str());
    return 1;
  }
  const BehaviorLibrary& library = *behaviors.library;
  if (!request.start_cost.empty() && library.CostIndex(request.start_cost) < 0) {
    std::string costs;
    for (const CostDefinition& c : library.costs) costs += (costs.empty() ? "" : ", ") + c.name;
    throw UsageError("run: --cost: library '" + library.name + "' has no cost '" + request.start_cost +
                     "' (valid: " + costs + ")");
  }
  // The scenario's operator input (with --behaviors, what the library lacks is rejected and reported), then
  // the command line's.
  if (!FindLibraryRobot(library, planner_flags.robot_description(), &request.robot_description, &error)) {
    std::fprintf(stderr, "hmpc run: error: %s\n", error.c_str());
    return 1;
  }
  if (!estimate && !estimator_flag.empty()) {
    throw UsageError("run: " + estimator_flag + " sets the state estimator: add --estimate or --shadow-estimate");
  }
  if (estimate) {
    EstimationSetup estimation;
    estimation.estimator = estimator_flags.options;
    if (request.robot_description) estimation.sensors = request.robot_description->sensors;
    estimation.seed = request.seed;
    estimation.shadow = shadow_estimate;
    request.estimation = estimation;
  }
  std::unique_ptr<Run> run = BuildRun(*setup, library, request, &error);
  if (!run) {
    std::fprintf(stderr, "hmpc: error: %s\n", error.c_str());
    return 1;
  }
  // The command line's --weight and --param, checked against the cost active when they apply (after the start
  // cost and the scenario's commands at the start): a mistake is a usage error, not a rejection in a run that
  // goes on.
  {
    const std::string& start = run->start_cost.empty() ? library.default_cost : run->start_cost;
    int active = std::max(0, library.CostIndex(start));
    const size_t first_own = run->loop.commands.size() - request.commands.size();
    for (size_t i = 0; i < run->loop.commands.size(); i++) {
      const AgentCommand& c = run->loop.commands[i].command;
      if (run->loop.commands[i].time > 0) continue;
      if (i >= first_own) {
        const std::string why = CommandError(library, c, active);
        if (!why.empty()) {
          throw UsageError(std::string("run: ") + (c.kind == AgentCommand::Kind::kSetWeight ? "--weight" : "--param") +
                           ": " + why);
        }
      }
      if (c.kind == AgentCommand::Kind::kSwitchCost && library.CostIndex(c.cost) >= 0) active = library.CostIndex(c.cost);
    }
  }
  run->loop.progress_interval = progress_interval;
  const ClosedLoopOptions& loop = run->loop;
  const std::vector<Push>& run_pushes = run->pushes;
  MpcAgent& agent = *run->system->agent;
  const unsigned seed = request.seed;
  // The trace samples every 10 ms of sim time (its rows are allocated here, not at 1 kHz).
  const mjModel* robot_model = run->system->robot->model();
  StateTrace trace(robot_model, trace_file.empty() ? 0 : loop.seconds, 0.01, run->estimated_state.get());
  // The video's frames are recorded as the run goes (allocation-free at 1 kHz) and rendered beside it at
  // SCHED_IDLE, in the time the planner and the 1 kHz loop leave; what is left renders after the run.
  std::vector<std::string> cost_names;
  for (const CostDefinition& c : library.costs) cost_names.push_back(c.name);
  std::unique_ptr<VideoWriter> video_writer;
  if (!video.path.empty()) {
    video_writer = VideoWriter::Create(robot_model, cost_names, video, loop.seconds, &error);
    if (!video_writer) throw UsageError("run: --video: " + error);
    if (!VideoEncoder::Available(&error)) {
      std::fprintf(stderr, "hmpc run: error: --video: %s\n", error.c_str());
      return 1;
    }
    video_writer->StartRendering();
  }
  // The operator's window on this run: the display is checked before the run starts (no display: one line,
  // exit 1), and the window watches the loop through a feed the 1 kHz thread fills without locks.
  std::unique_ptr<RunFeed> feed;
  if (with_view) {
    if (!OpenDisplay(&error)) {
      std::fprintf(stderr, "hmpc run: --view: no display (%s); run it where there is one, or under Xvfb\n",
                   error.c_str());
      return 1;
    }
    feed = std::make_unique<RunFeed>(agent, robot_model, scenario, run->planning_model.contacts,
                                     run->estimated_state.get());
  }
  const std::function<void(const mjData*)> record = [&](const mjData* d) {
    if (!trace_file.empty()) trace.Record(d, agent.active_cost());
    if (video_writer) video_writer->frames().Record(d, agent.active_cost());
    if (feed) feed->Record(d);
  };
  const bool observed = !trace_file.empty() || !video.path.empty() || feed;

  FILE* out = json ? stderr : stdout;
  std::fprintf(out, "hmpc run %s: behaviors %s (%s, hash %s); scenario %s\n", scenario.c_str(), library.name.c_str(),
               library.source.c_str(), library.content_hash.c_str(), setup->source.c_str());
  std::fprintf(out,
               "hmpc run %s: %s mode, %.1f s, seed %u, %d planner threads, %d knots over %.2f s, model %s, "
               "planning contacts %s\n",
               scenario.c_str(), loop.mode == ClosedLoopOptions::Mode::kLockstep ? "lockstep" : "realtime",
               loop.seconds, seed, agent.planner().threads(), run->planner.schedule.knots,
               run->planner.schedule.horizon, run->system->robot_path.c_str(),
               PlanningContactsName(run->planning_model.contacts));
  if (request.estimation) {
    const SensorSpec& sensors = request.estimation->sensors;
    std::fprintf(out, "hmpc run %s: %s from the robot's sensors (IMU on %s, accelerometer noise %g m/s^2 and "
                 "bias spread %g m/s^2, spikes %g a reading; drawn by seed %u), calibrated in the harness for %g s first\n",
                 scenario.c_str(),
                 request.estimation->shadow ? "the simulator's truth; beside it (measured, not used) the state estimated"
                                            : "state estimated",
                 sensors.imu_body.c_str(), sensors.accel_noise, sensors.accel_bias,
                 sensors.outlier_probability, request.estimation->seed, request.estimation->estimator.calibration_seconds);
  } else {
    std::fprintf(out, "hmpc run %s: state: the simulator's truth (--estimate: from the robot's sensors)\n", scenario.c_str());
  }
  std::fprintf(out, "hmpc run %s: planner %s", scenario.c_str(), DescribeTuning(run->planner).c_str());
  if (loop.mode == ClosedLoopOptions::Mode::kLockstep) {
    if (loop.measured_plan_time) {
      std::fprintf(out, "; an iteration takes its measured time\n");
    } else {
      std::fprintf(out, "; an iteration takes %g ms of sim time\n", loop.lockstep_plan_time * 1000);
    }
  } else {
    std::fprintf(out, "\n");
  }
  const std::string cost_substeps = DescribeCostSubsteps(agent.planner(), library);
  if (!cost_substeps.empty()) {
    std::fprintf(out, "hmpc run %s: costs with a substep of their own: %s\n", scenario.c_str(), cost_substeps.c_str());
  }
  for (const Push& p : run_pushes) {
    const double n = std::hypot(p.dx, p.dy);
    std::fprintf(out, "  push scheduled: %.0f N for %.2f s at t=%.2f s toward (%.2f, %.2f)\n", p.force, p.duration,
                 p.time, p.dx / n, p.dy / n);
  }
  for (const ScheduledCommand& c : loop.commands) {
    if (c.time > 0) std::fprintf(out, "  operator command scheduled at t=%.2f s: %s\n", c.time, Describe(c.command).c_str());
  }
  size_t next_push = 0;
  std::vector<CostSwitch> switches;  // every switch of the run, for --json
  auto print_events = [&]() {
    for (const CommandResult& r : agent.TakeCommandResults()) {
      std::fprintf(out, "  operator: %s%s\n", r.accepted ? "" : "REJECTED: ", r.message.c_str());
    }
    for (const CostSwitch& c : agent.TakeSwitches()) {
      std::fprintf(out, "  t=%6.2f s  switch %s -> %s  (%s)\n", c.time, library.costs[c.from].name.c_str(),
                   library.costs[c.to].name.c_str(), c.reason.c_str());
      switches.push_back(c);
    }
  };
  // On the wall clock, a policy lag well past the iteration the scenario is tuned for (its lockstep figure)
  // means the robot acts on older plans than the behavior was made for: said once per window, with the hint.
  const double lag_bound_ms = 1.5 * loop.lockstep_plan_time * 1000;
  char lag_what[96];
  std::snprintf(lag_what, sizeof(lag_what), "of the progress reports with a policy lag over %.0f ms", lag_bound_ms);
  KeepUpReport keep_up(5, 0.5, lag_what, "ms");
  const std::function<void(const ClosedLoopProgress&)> progress = [&](const ClosedLoopProgress& p) {
    print_events();
    std::string behind;
    if (loop.mode == ClosedLoopOptions::Mode::kRealtime &&
        keep_up.Sample(p.sim_time, p.policy_lag_ms > lag_bound_ms, p.policy_lag_ms, &behind)) {
      std::fprintf(out, "hmpc run %s: %s\n", scenario.c_str(), behind.c_str());
    }
    std::string events;
    while (next_push < run_pushes.size() && run_pushes[next_push].time <= p.sim_time + 5e-4) {  // half a physics step
      char buffer[96];
      std::snprintf(buffer, sizeof(buffer), "  <- pushed %.0f N at t=%.2f s", run_pushes[next_push].force,
                    run_pushes[next_push].time);
      events += buffer;
      next_push++;
    }
    std::fprintf(out, "t=%6.2f s  cost=%9.4f  lag=%5.1f ms  iteration=%5.1f ms  mu=%7.2g  step=%4.2f  torso=%.3f m  [%s]%s\n",
                 p.sim_time, p.cost, p.policy_lag_ms, p.iteration_ms, p.mu, p.alpha, p.torso_height,
                 p.active_cost.c_str(), events.c_str());
    std::fflush(out);
  };
  RunOutcome outcome;
  std::atomic<bool> stop_run{false};
  bool window_failed = false;
  if (feed) {
    // GLFW's window belongs to the main thread: the run goes to a thread of its own, started before the main
    // thread lowers its priority (so that it keeps its own) but running only once the window is open (opening
    // it at a low priority beside a running planner would take seconds of the run). Closing the window stops
    // the run.
    run->loop.stop = &stop_run;
    enum { kWait, kGo, kSkip };
    std::atomic<int> start{kWait};
    std::atomic<bool> run_done{false};
    std::thread runner([&] {
      while (start.load() == kWait) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      if (start.load() == kGo) outcome = RunScenario(*run, record, progress);
      run_done.store(true);
    });
    ApplyViewPriority(view.priority);
    view.window.name = "hmpc run";
    view.window.on_open = [&start] { start.store(kGo); };
    bool closed_by_user = false;
    window_failed = RunOperatorWindow(*feed, robot_model, &library, view.window, [&] { return run_done.load(); },
                                      &closed_by_user) != 0;
    const bool ran = start.exchange(kSkip) == kGo;
    stop_run.store(true);
    runner.join();
    CloseDisplay();
    if (!ran) {
      std::fprintf(stderr, "hmpc run: error: --view: the window did not open; nothing ran\n");
      return 1;
    }
    if (closed_by_user) {
      std::fprintf(out, "hmpc run %s: the window was closed; stopping the run\n", scenario.c_str());
    }
  } else {
    outcome = RunScenario(*run, observed ? record : nullptr, progress);
  }
  const ClosedLoopResult& result = outcome.result;

  print_events();
  if (!trace_file.empty()) {
    if (!trace.Write(trace_file, cost_names, &error)) std::fprintf(stderr, "hmpc: error: %s\n", error.c_str());
  }
  bool video_failed = false;
  VideoReport video_report;
  if (video_writer) {
    if (video_writer->Finish(&video_report, &error)) {
      std::fprintf(out, "video: %s, %d frames of %dx%d at %g frames a second of sim time, camera %s; %.2f s of "
                   "rendering and encoding after the run (%s)\n", video.path.c_str(), video_report.frames,
                   video.render.width, video.render.height, kVideoFps, video.render.camera.c_str(),
                   video_report.render_seconds, video_report.renderer.c_str());
    } else {
      std::fprintf(stderr, "hmpc run: error: --video: %s\n", error.c_str());
      video_failed = true;
    }
  }
  const std::string measure = MeasureSummary(outcome.measure);
  std::fprintf(out, "%s after %.2f s sim (%.2f s wall, real-time factor %.2f): %d iterations, iteration median %.1f ms, "
               "lag median %.1f ms, lowest torso %.3f m, final cost %s%s%s\n",
               result.fell ? "FELL" : "did not fall", result.sim_seconds, result.wall_seconds,
               result.wall_seconds > 0 ? result.sim_seconds / result.wall_seconds : 0.0, result.iterations,
               Median(result.iteration_ms), Median(result.policy_lag_ms), result.min_torso_height,
               library.costs[agent.active_cost()].name.c_str(), measure.empty() ? "" : "; ", measure.c_str());
  if (outcome.estimation) {
    std::fprintf(out, "estimate against the truth: %s\n", DescribeEstimation(*outcome.estimation).c_str());
  }
  if (result.non_finite_iterations > 0) {
    std::fprintf(out, "DIVERGED: %ld planning iterations met a value that is not finite and made no policy (the "
                 "robot kept its last good policy, if it had one); the first: %s\n", result.non_finite_iterations,
                 result.non_finite.c_str());
  }
  // The bounds hold for the scenario's whole run: a run shortened or lengthened with --seconds reports them but
  // is not judged by them.
  const bool judged = !setup->pass.empty() && loop.seconds == setup->seconds && !result.diverged && !result.stopped;
  if (!setup->pass.empty() && !judged) {
    std::fprintf(out, "bounds of %s not judged: they hold for its %g s, this run lasted %g s%s\n", setup->source.c_str(),
                 setup->seconds, result.sim_seconds, result.diverged ? " and diverged" : result.stopped ? " (stopped)" : "");
  } else if (judged) {
    if (outcome.missed.empty()) {
      std::fprintf(out, "PASS: every bound of %s holds\n", setup->source.c_str());
    } else {
      std::string missed;
      for (const std::string& m : outcome.missed) missed += (missed.empty() ? "" : "; ") + m;
      std::fprintf(out, "MISSED: %s (bounds of %s)\n", missed.c_str(), setup->source.c_str());
    }
  }
  if (json) {
    std::vector<std::string> push_list;
    for (const Push& p : run_pushes) {
      JsonObject o;
      o.Add("force_n", p.force).Add("time_s", p.time).Add("duration_s", p.duration).Add("dx", p.dx).Add("dy", p.dy);
      push_list.push_back(o.str());
    }
    JsonObject o;
    o.Add("scenario", setup->name)
        .Add("scenario_file", setup->source)
        .Add("mode", loop.mode == ClosedLoopOptions::Mode::kLockstep ? "lockstep" : "realtime")
        .Add("seed", static_cast<int>(seed))
        .Add("fell", result.fell)
        .Add("fall_height_m", loop.fall_height)
        .Add("diverged", result.diverged)
        .Add("non_finite_iterations", static_cast<int>(result.non_finite_iterations))
        .Add("non_finite", result.non_finite)
        .Add("stopped", result.stopped)
        .Add("sim_seconds", result.sim_seconds)
        .Add("wall_seconds", result.wall_seconds)
        .Add("realtime_factor", result.wall_seconds > 0 ? result.sim_seconds / result.wall_seconds : 0.0)
        .Add("keep_up_windows_behind", static_cast<int>(keep_up.windows_behind()))
        .Add("iterations", result.iterations)
        .Add("iteration_ms", Summary(result.iteration_ms))
        .Add("policy_lag_ms", Summary(result.policy_lag_ms))
        .Add("min_torso_height", result.min_torso_height)
        .Add("final_cost", library.costs[agent.active_cost()].name)
        .AddRaw("pushes", push_list)
        .Add("state", outcome.estimation && !request.estimation->shadow ? "estimate" : "true");
    if (outcome.estimation) {
      o.Add("estimation", EstimationJson(*outcome.estimation));
    }
    std::vector<std::string> switch_list;
    for (const CostSwitch& c : switches) {
      JsonObject sw;
      sw.Add("time_s", c.time).Add("from", library.costs[c.from].name).Add("to", library.costs[c.to].name).Add("reason", c.reason);
      switch_list.push_back(sw.str());
    }
    o.AddRaw("switches", switch_list);
    // Every iteration and every policy's lag, as columns, for plots (scripts/plot.py) and scripts.
    std::vector<std::string> iteration_costs;
    for (const int c : result.cost_index) iteration_costs.push_back(JsonQuote(library.costs[c].name));
    JsonObject iterations;
    iterations.Add("plan_time_s", result.plan_time)
        .AddRaw("active_cost", iteration_costs)
        .Add("cost", result.planned_cost)
        .Add("iteration_ms", result.iteration_ms)
        .Add("rollout_ms", result.rollout_ms)
        .Add("derivatives_ms", result.derivatives_ms)
        .Add("backward_ms", result.backward_ms)
        .Add("line_search_ms", result.line_search_ms);
    o.Add("iterations", iterations).Add("policy_lags_ms", result.policy_lag_ms);
    o.Add("measure", MeasureJson(outcome.measure));
    std::vector<std::string> missed_list;
    for (const std::string& m : outcome.missed) missed_list.push_back(JsonQuote(m));
    if (!video.path.empty()) {
      JsonObject v;
      v.Add("file", video.path).Add("written", !video_failed).Add("frames", video_report.frames)
          .Add("width", video.render.width).Add("height", video.render.height).Add("camera", video.render.camera)
          .Add("seconds_after_run", video_report.render_seconds);
      o.Add("video", v);
    }
    o.Add("bounds_judged", judged).Add("passed", outcome.missed.empty()).AddRaw("missed", missed_list);
    std::printf("%s\n", o.str().c_str());
  }
  if (video_failed || window_failed) return 1;
  if (result.fell || result.diverged) return 3;
  return judged && !outcome.missed.empty() ? 4 : 0;
}

}  // namespace hmpc
