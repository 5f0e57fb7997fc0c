// `hmpc view`: the seed's operator interface over LCM (OperatorWindow on a LiveFeed): a window that shows the
// robot from its state messages with the newest policy's plan, the planner's status and a live plot of its
// timing, and sends the operator's commands (cost switches, weights, parameters, pause and resume) as `hmpc op`
// does. A separate process: it never blocks the system it watches.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "runtime/cli/behavior_selection.h"
#include "runtime/cli/commands.h"
#include "runtime/cli/scenario_catalog.h"
#include "runtime/cli/usage_error.h"
#include "runtime/cli/view_flags.h"
#include "runtime/model/model_search_path.h"
#include "runtime/model/robot_models.h"
#include "runtime/system/lcm_process.h"
#include "runtime/system/lcm_transport.h"
#include "runtime/view/live_feed.h"
#include "runtime/view/operator_window.h"

namespace hmpc {

using Clock = std::chrono::steady_clock;

int ViewCommand(const std::vector<std::string>& args) {
  ArgumentCursor cursor(args, "view");
  std::string url, model_file, behaviors_file;
  double wait = 30;
  ViewFlagValues view;
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (ParseViewFlag(a, cursor, "", &view)) continue;
    if (a == "--url") {
      url = cursor.Value(a);
    } else if (a == "--wait") {
      wait = cursor.Number(a, 0.1, 3600);
    } else if (a == "--model") {
      model_file = cursor.Value(a);
    } else if (a == "--behaviors") {
      behaviors_file = cursor.Value(a);
    } else {
      std::vector<std::string> valid = {"--url", "--wait", "--model", "--behaviors"};
      const std::vector<std::string> window = ViewFlags("");
      valid.insert(valid.end(), window.begin(), window.end());
      cursor.Unknown(a, valid);
    }
  }

  // Set before any thread starts, so that LCM's and the software renderer's threads inherit it.
  ApplyViewPriority(view.priority);
  // The display first: without one there is nothing to do, and it says so in one line.
  std::string error;
  if (!OpenDisplay(&error)) {
    std::fprintf(stderr, "hmpc view: no display (%s); run it where there is one, or under Xvfb (xvfb-run hmpc view)\n",
                 error.c_str());
    return 1;
  }
  std::unique_ptr<LiveFeed> feed = LiveFeed::Open(url, &error);
  if (!feed) {
    std::fprintf(stderr, "hmpc view: error: %s\n", error.c_str());
    CloseDisplay();
    return 1;
  }
  // The planner's status names the scenario, hence the behavior (the weights' ranges, the parameters) and the
  // robot model.
  std::printf("hmpc view: waiting for the planner's status on %s\n", feed->Where().c_str());
  std::fflush(stdout);
  LiveSnapshot live;
  const StopToken stop;
  const auto wait_end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wait));
  while (live.statuses == 0 && Clock::now() < wait_end && !stop.stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    feed->Read(&live, false);
  }
  if (live.statuses == 0) {
    std::fprintf(stderr, "hmpc view: no status from the planner in %g s (is hmpc plan running, on the same URL?)\n", wait);
    CloseDisplay();
    return 1;
  }
  const BehaviorLibrary* library = nullptr;
  SelectedBehaviors behaviors;
  std::string robot_model = model_file;
  if (const std::optional<Scenario> scenario = FindScenario(live.status.scenario.empty() ? "stand" : live.status.scenario,
                                                            &error)) {
    behaviors = SelectBehaviors(scenario->behavior, behaviors_file, &error);
    library = behaviors.library;
    if (!library && !behaviors_file.empty()) {
      std::fprintf(stderr, "hmpc view: error: %s\n", error.c_str());
      CloseDisplay();
      return 1;
    }
  }
  if (library && !live.status.spec_hash.empty() && live.status.spec_hash != library->content_hash) {
    std::printf("hmpc view: the planner's behaviors (hash %s) are not library '%s' (hash %s): the weights' ranges "
                "are guessed and the targets not drawn (--behaviors LIB.so names the planner's)\n",
                live.status.spec_hash.c_str(), library->name.c_str(), library->content_hash.c_str());
  }
  if (robot_model.empty()) {
    if (!library) {
      std::fprintf(stderr, "hmpc view: error: the planner runs scenario '%s', which this hmpc does not know; name the "
                   "robot with --model FILE\n", live.status.scenario.c_str());
      CloseDisplay();
      return 1;
    }
    robot_model = library->robot_model;
  }
  std::string model_path;
  if (!ResolveModelPath(robot_model, &model_path, &error)) {
    std::fprintf(stderr, "hmpc view: error: %s\n", error.c_str());
    CloseDisplay();
    return 1;
  }
  const UniqueModel model = LoadSimulationModel(model_path, SimulationModelOptions(), &error);
  if (!model) {
    std::fprintf(stderr, "hmpc view: error: %s\n", error.c_str());
    CloseDisplay();
    return 1;
  }
  const int code = RunOperatorWindow(*feed, model.get(), library, view.window, [&stop] { return stop.stop_requested(); },
                                     nullptr);
  feed.reset();
  CloseDisplay();
  return code;
}

}  // namespace hmpc
