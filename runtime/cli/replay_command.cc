// `hmpc replay FILE`: re-runs the planner offline on the states a run logged (hmpc up --log FILE), one iteration
// per logged policy from the state that policy was planned from, and reports where the new policies differ
// from the logged ones (the first knot's controls, and the reference state at the last knot). With --video it
// renders the logged robot states into a video too (only that with --video-only).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "hmpc/lcmt_operator_command.hpp"
#include "hmpc/lcmt_planner_status.hpp"
#include "hmpc/lcmt_policy.hpp"
#include "hmpc/lcmt_robot_state.hpp"
#include "runtime/cli/behavior_selection.h"
#include "runtime/cli/commands.h"
#include "runtime/cli/planner_flags.h"
#include "runtime/cli/robot_catalog.h"
#include "runtime/cli/usage_error.h"
#include "runtime/cli/video_flags.h"
#include "runtime/lcm/planner_settings_message.h"
#include "runtime/lcm/state_message.h"
#include "runtime/agent/command_schedule.h"
#include "runtime/cli/scenario_catalog.h"
#include "runtime/lcm/operator_command_message.h"
#include "runtime/sim/run_builder.h"
#include "runtime/system/lcm_transport.h"
#include "runtime/util/json_writer.h"
#include "runtime/util/statistics.h"
#include "runtime/view/video.h"
#include "runtime/view/video_encoder.h"

namespace hmpc {
namespace {

// A logged robot state, with the cost of the newest policy logged before it.
struct LoggedState {
  lcmt_robot_state state;
  std::string cost;
};

// Renders the logged states into the video (the robot as the simulation loads it). False and why.
bool ReplayVideo(const std::string& robot_path, const BehaviorLibrary& library, const std::vector<LoggedState>& states,
                 const VideoOptions& options, VideoReport* report, long* skipped, std::string* error) {
  const UniqueModel model = LoadSimulationModel(robot_path, SimulationModelOptions(), error);
  if (!model) return false;
  std::vector<std::string> cost_names;
  for (const CostDefinition& c : library.costs) cost_names.push_back(c.name);
  const double seconds = states.empty() ? 0 : states.back().state.time - states.front().state.time;
  std::unique_ptr<VideoWriter> writer = VideoWriter::Create(model.get(), cost_names, options, seconds, error);
  if (!writer) throw UsageError("replay: --video: " + *error);
  writer->StartRendering();
  State state;
  state.Allocate(model.get());
  for (const LoggedState& l : states) {
    std::string why;
    if (!StateFromMessage(l.state, model.get(), &state, &why)) {
      (*skipped)++;
      continue;
    }
    writer->frames().Record(state.time, state.qpos.data(), library.CostIndex(l.cost));
  }
  return writer->Finish(report, error);
}

JsonObject VideoJson(const VideoOptions& options, const VideoReport& report, long skipped) {
  JsonObject v;
  v.Add("file", options.path).Add("frames", report.frames).Add("width", options.render.width)
      .Add("height", options.render.height).Add("camera", options.render.camera)
      .Add("states_skipped", static_cast<int>(skipped)).Add("seconds", report.render_seconds);
  return v;
}

}  // namespace

int ReplayCommand(const std::vector<std::string>& args) {
  ArgumentCursor cursor(args, "replay");
  std::string file, scenario_name, behaviors_file;  // scenario: the flag's, else the log's
  double threshold = 1e-6;
  bool json = false;
  bool video_only = false;
  VideoOptions video;
  PlannerFlagValues planner_flags;
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (planner_flags.Parse(a, cursor) || ParseVideoFlag(a, cursor, &video)) continue;
    if (a == "--scenario") {
      scenario_name = cursor.Value(a);
    } else if (a == "--behaviors") {
      behaviors_file = cursor.Value(a);
    } else if (a == "--threshold") {
      threshold = cursor.Number(a, 0, 1e6);
    } else if (a == "--json") {
      json = true;
    } else if (a == "--video-only") {
      video_only = true;
    } else if (!a.empty() && a[0] == '-') {
      std::vector<std::string> valid = PlannerFlags();
      valid.insert(valid.end(), {"--scenario", "--behaviors", "--threshold", "--json", "--video-only"});
      const std::vector<std::string> video_flags = VideoFlags();
      valid.insert(valid.end(), video_flags.begin(), video_flags.end());
      cursor.Unknown(a, valid);
    } else if (file.empty()) {
      file = a;
    } else {
      throw UsageError("replay: one log at a time");
    }
  }
  if (file.empty()) {
    throw UsageError("replay: usage: hmpc replay FILE [--scenario NAME] [--threshold U] [--json] [--video FILE.mp4 "
                     "[--video-size WxH] [--video-camera NAME|track] [--video-only]]");
  }
  if (video_only && video.path.empty()) throw UsageError("replay: --video-only needs --video FILE");
  std::string error;
  if (!video.path.empty() && !VideoEncoder::Available(&error)) {
    std::fprintf(stderr, "hmpc replay: error: --video: %s\n", error.c_str());
    return 1;
  }
  if (!scenario_name.empty() && !FindScenario(scenario_name, &error)) throw UsageError("replay: " + error);

  // The log: the first state (where the planner warmed up), the policies, the operator's commands.
  lcm::LogFile log(file, "r");
  if (!log.good()) {
    std::fprintf(stderr, "hmpc replay: error: cannot read the log '%s'\n", file.c_str());
    return 1;
  }
  struct Logged {
    int64_t timestamp;
    bool is_policy;
    lcmt_policy policy{};  // generated LCM types leave members unset
    lcmt_operator_command command{};  // generated LCM types leave members unset
  };
  std::vector<Logged> events;
  lcmt_robot_state first_state{};  // generated LCM types leave members unset
  bool have_first = false;
  lcmt_planner_status first_status{};  // generated LCM types leave members unset
  bool have_status = false;
  long undecodable = 0;
  // For --video: the first state of each frame's slot (1/kVideoFps of the log's time from the first state), not
  // every state of a 1 kHz log.
  std::vector<LoggedState> states;
  long logged_states = 0;
  std::string newest_cost;
  const auto slot = [&](double time) { return std::floor((time - first_state.time + 5e-7) * kVideoFps); };
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    const auto* data = static_cast<const uint8_t*>(e->data);
    if (e->channel == kStateChannel && !video.path.empty()) {
      LoggedState l{{}, newest_cost};
      if (l.state.decode(data, 0, e->datalen) == e->datalen) {
        if (!have_first) first_state = l.state;
        have_first = true;
        logged_states++;
        if (states.empty() || slot(l.state.time) > slot(states.back().state.time)) states.push_back(std::move(l));
      } else {
        undecodable++;
      }
    } else if (e->channel == kStateChannel && !have_first) {
      have_first = first_state.decode(data, 0, e->datalen) == e->datalen;
      undecodable += !have_first;
    } else if (e->channel == kStatusChannel && !have_status) {
      have_status = first_status.decode(data, 0, e->datalen) == e->datalen;
      undecodable += !have_status;
    } else if (e->channel == kPolicyChannel) {
      Logged l{e->timestamp, true, {}, {}};
      if (l.policy.decode(data, 0, e->datalen) == e->datalen) {
        newest_cost = l.policy.cost;
        events.push_back(l);
      } else {
        undecodable++;
      }
    } else if (e->channel == kCommandChannel) {
      Logged l{e->timestamp, false, {}, {}};
      if (l.command.decode(data, 0, e->datalen) == e->datalen) {
        events.push_back(l);
      } else {
        undecodable++;
      }
    }
  }
  if (!have_first || (events.empty() && !video_only)) {
    std::fprintf(stderr, "hmpc replay: error: the log has no robot state or no policy (record one with hmpc up --log)\n");
    return 1;
  }

  // The scenario: the one given, else the one the planner's status names, else stand (a log without status).
  const bool scenario_given = !scenario_name.empty();
  const bool scenario_from_log = !scenario_given && have_status && !first_status.scenario.empty();
  if (scenario_from_log) scenario_name = first_status.scenario;
  if (scenario_name.empty()) scenario_name = "stand";
  const std::optional<Scenario> scenario = FindScenario(scenario_name, &error);
  if (!scenario) {
    std::fprintf(stderr, "hmpc replay: error: the log's planner ran scenario '%s', which this hmpc cannot run (%s); "
                 "name one with --scenario\n", scenario_name.c_str(), error.c_str());
    return 1;
  }

  const SelectedBehaviors behaviors = SelectBehaviors(scenario->behavior, behaviors_file, &error);
  if (!behaviors.library) {
    std::fprintf(stderr, "hmpc replay: error: %s\n", error.c_str());
    return 1;
  }
  // Plan as the logged run's planner did: the scenario's settings, then those its status messages recorded,
  // then the flags given here.
  PlannerSettings logged;
  const bool settings_from_log = have_status && PlannerSettingsFromStatus(first_status, &logged);
  RunRequest request;
  request.planner = planner_flags.settings().Over(logged);
  request.with_robot = false;
  if (!FindLibraryRobot(*behaviors.library, planner_flags.robot_description(), &request.robot_description, &error)) {
    std::fprintf(stderr, "hmpc replay: error: %s\n", error.c_str());
    return 1;
  }
  std::unique_ptr<Run> run = BuildRun(*scenario, *behaviors.library, request, &error);
  if (!run) {
    std::fprintf(stderr, "hmpc replay: error: %s\n", error.c_str());
    return 1;
  }
  VideoReport video_report;
  long states_skipped = 0;
  if (!video.path.empty()) {
    if (!ReplayVideo(run->system->robot_path, *behaviors.library, states, video, &video_report, &states_skipped,
                     &error)) {
      std::fprintf(stderr, "hmpc replay: error: --video: %s\n", error.c_str());
      return 1;
    }
    std::fprintf(json ? stderr : stdout, "hmpc replay: video %s, %d frames of %dx%d at %g frames a second of the "
                 "log's time, camera %s, from the log's %ld states (%ld of another model skipped) in %.2f s\n",
                 video.path.c_str(), video_report.frames, video.render.width, video.render.height, kVideoFps,
                 video.render.camera.c_str(), logged_states, states_skipped, video_report.render_seconds);
    if (video_only) {
      if (json) {
        JsonObject o;
        o.Add("log", file).Add("video", VideoJson(video, video_report, states_skipped));
        std::printf("%s\n", o.str().c_str());
      }
      return 0;
    }
  }
  MpcAgent& agent = *run->system->agent;
  const mjModel* m = run->system->planning_model.get();
  State state;
  state.Allocate(m);
  if (!StateFromMessage(first_state, m, &state, &error)) {
    std::fprintf(stderr, "hmpc replay: error: the first state: %s\n", error.c_str());
    return 1;
  }
  // As hmpc plan does: the scenario's commands due at the first state, then the warm-up from it before the first
  // published policy.
  CommandSchedule schedule(run->loop.commands, state.time);
  agent.PublishState(state);
  schedule.SubmitDue(state.time, agent);
  for (int i = 0; i < kWarmupIterations; i++) agent.PlanIterationFrom(state.time);

  std::vector<double> control_diff, reference_diff;
  std::vector<std::string> differing;
  long compared = 0, over = 0;
  for (const Logged& e : events) {
    if (!e.is_policy) {
      // Pause and resume change no plan; an unknown kind the planner refused.
      AgentCommand c;
      if (FromOperatorMessage(e.command, &c) == OperatorRequest::kAgent) agent.Submit(c);
      continue;
    }
    const lcmt_policy& logged = e.policy;
    if (logged.plan_nq != m->nq || logged.plan_nv != m->nv || logged.nu != m->nu) {
      std::fprintf(stderr, "hmpc replay: error: the log's policies are for another model\n");
      return 1;
    }
    state.time = logged.plan_time;
    std::copy(logged.plan_qpos.begin(), logged.plan_qpos.end(), state.qpos.begin());
    std::copy(logged.plan_qvel.begin(), logged.plan_qvel.end(), state.qvel.begin());
    agent.PublishState(state);
    schedule.SubmitDue(state.time, agent);
    // The planner planned from the logged state rolled ahead to the policy's first knot.
    agent.PlanIterationFrom(logged.knots > 0 ? logged.time[0] : logged.plan_time);
    const LinearFeedbackPolicy& replayed = agent.planner().policy();
    double du = 0, dq = 0;
    for (int i = 0; i < m->nu; i++) du = std::max(du, std::fabs(replayed.ctrl[i] - logged.ctrl[i]));
    const int last = std::min(replayed.knots, logged.knots) - 1;
    for (int i = 0; i < m->nq; i++) {
      dq = std::max(dq, std::fabs(replayed.qpos[last * m->nq + i] - logged.qpos[last * m->nq + i]));
    }
    control_diff.push_back(du);
    reference_diff.push_back(dq);
    compared++;
    if (du > threshold) {
      over++;
      if (differing.size() < 10) {
        char line[160];
        std::snprintf(line, sizeof(line), "t=%.3f s (policy %lld, cost %s): first-knot controls differ by %.3g", logged.plan_time,
                      static_cast<long long>(logged.sequence), logged.cost.c_str(), du);
        differing.push_back(line);
      }
    }
  }
  if (json) {
    JsonObject o;
    o.Add("log", file)
        .Add("policies", static_cast<int>(compared))
        .Add("differing", static_cast<int>(over))
        .Add("threshold", threshold)
        .Add("control_difference_median", Median(control_diff))
        .Add("control_difference_max", control_diff.empty() ? 0.0 : *std::max_element(control_diff.begin(), control_diff.end()))
        .Add("reference_difference_median", Median(reference_diff))
        .Add("undecodable", static_cast<int>(undecodable))
        .Add("settings_from_log", settings_from_log)
        .Add("scenario", scenario->name)
        .Add("scenario_from_log", scenario_from_log);
    if (!video.path.empty()) o.Add("video", VideoJson(video, video_report, states_skipped));
    std::printf("%s\n", o.str().c_str());
  } else {
    std::printf("hmpc replay: scenario %s (%s); planner settings from %s\n", scenario->name.c_str(),
                scenario_from_log ? "from the log" : scenario_given ? "given" : "the log names none",
                settings_from_log ? "the log's status messages" : "the scenario (the log records none)");
    std::printf("hmpc replay: %ld policies re-planned from their logged states; %ld differ by more than %g in the "
                "first knot's controls (median %.3g, max %.3g; reference at the last knot: median %.3g); %ld "
                "undecodable messages\n",
                compared, over, threshold, Median(control_diff),
                control_diff.empty() ? 0.0 : *std::max_element(control_diff.begin(), control_diff.end()),
                Median(reference_diff), undecodable);
    for (const std::string& d : differing) std::printf("  %s\n", d.c_str());
  }
  return 0;
}

}  // namespace hmpc
