// `hmpc bench fidelity [SCENARIO]`: how far each planning contact model's open-loop prediction drifts from the
// simulated robot, from the states and under the controls of one lockstep run of the scenario.
#include <cstdio>
#include <string>
#include <vector>

#include "runtime/cli/behavior_selection.h"
#include "runtime/cli/commands.h"
#include "runtime/cli/planner_flags.h"
#include "runtime/cli/robot_catalog.h"
#include "runtime/cli/scenario_catalog.h"
#include "runtime/cli/usage_error.h"
#include "runtime/sim/prediction_fidelity.h"
#include "runtime/sim/run_builder.h"
#include "runtime/util/json_writer.h"

namespace hmpc {

int BenchFidelityCommand(const std::vector<std::string>& args) {
  ArgumentCursor cursor(args, "bench fidelity");
  std::string scenario_name = "shuffle";
  RunRequest request;
  request.seconds = 4;
  request.seed = 1;
  request.pushes = std::vector<Push>();  // a push is no prediction error: none
  FidelityOptions fidelity;
  bool json = false, named = false;
  PlannerFlagValues planner_flags;
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (planner_flags.Parse(a, cursor)) continue;
    if (a == "--seconds") {
      request.seconds = cursor.Number(a, 1, 1e4);
    } else if (a == "--seed") {
      request.seed = static_cast<unsigned>(cursor.Integer(a, 0, 1 << 30));
    } else if (a == "--step") {
      fidelity.step = cursor.Number(a, 0.001, 0.05);
    } else if (a == "--json") {
      json = true;
    } else if (!named && !a.empty() && a[0] != '-') {
      scenario_name = a;
      named = true;
    } else {
      std::vector<std::string> valid = {"SCENARIO", "--seconds", "--seed", "--step", "--json"};
      valid.insert(valid.end(), PlannerFlags().begin(), PlannerFlags().end());
      cursor.Unknown(a, valid);
    }
  }
  request.planner = planner_flags.settings();
  std::string error;
  const std::optional<Scenario> scenario = FindScenario(scenario_name, &error);
  if (!scenario) throw UsageError("bench fidelity: " + error);
  const SelectedBehaviors behaviors = SelectBehaviors(scenario->behavior, "", &error);
  if (!behaviors.library) {
    std::fprintf(stderr, "hmpc bench fidelity: error: %s\n", error.c_str());
    return 1;
  }
  const BehaviorLibrary& library = *behaviors.library;
  // The run plans with the contacts the flags name (the robot's default); both models then predict from its
  // states, the smooth one as the description (--robot-description) declares it.
  const std::string& description = planner_flags.robot_description();
  if (!FindLibraryRobot(library, description, &request.robot_description, &error)) {
    std::fprintf(stderr, "hmpc bench fidelity: error: %s\n", error.c_str());
    return 1;
  }
  std::unique_ptr<Run> run = BuildRun(*scenario, library, request, &error);
  if (!run) {
    std::fprintf(stderr, "hmpc bench fidelity: error: %s\n", error.c_str());
    return 1;
  }
  RecordedRun recorded;
  const mjModel* simulation = run->system->robot->model();
  const RunOutcome outcome = RunScenario(*run, [&](const mjData* d) { recorded.Append(simulation, d); }, nullptr);

  JsonObject models;
  std::string table;
  int windows = 0;
  for (PlanningContacts contacts : {PlanningContacts::kMujoco, PlanningContacts::kSmooth}) {
    PlanningModelOptions options = request.planning_model;
    if (!ResolvePlanningContacts(library, contacts, &options, &error, description)) {
      std::fprintf(stderr, "hmpc bench fidelity: error: %s\n", error.c_str());
      return 1;
    }
    UniqueModel planning = LoadPlanningModel(run->system->robot_path, library, options, &error);
    FidelityResult r;
    if (!planning || !MeasurePredictionFidelity(planning.get(), simulation, recorded, fidelity, &r, &error)) {
      std::fprintf(stderr, "hmpc bench fidelity: error: %s\n", error.c_str());
      return 1;
    }
    windows = r.windows;
    models.Add(PlanningContactsName(contacts), JsonObject()
                                                   .Add("torso_median_m", r.torso_median)
                                                   .Add("torso_max_m", r.torso_max)
                                                   .Add("feet_median_m", r.feet_median)
                                                   .Add("feet_max_m", r.feet_max));
    char line[256];
    std::snprintf(line, sizeof(line), "  %-7s", PlanningContactsName(contacts));
    table += line;
    for (size_t h = 0; h < r.horizons.size(); h++) {
      std::snprintf(line, sizeof(line), "  %5.3f %5.3f", r.torso_median[h], r.torso_max[h]);
      table += line;
    }
    table += "   ";
    for (size_t h = 0; h < r.horizons.size(); h++) {
      std::snprintf(line, sizeof(line), "  %5.3f %5.3f", r.feet_median[h], r.feet_max[h]);
      table += line;
    }
    table += "\n";
  }
  if (json) {
    std::printf("%s\n", JsonObject()
                            .Add("scenario", scenario->name)
                            .Add("seconds", *request.seconds)
                            .Add("seed", static_cast<int>(request.seed))
                            .Add("fell", outcome.result.fell)
                            .Add("step_s", fidelity.step)
                            .Add("windows", windows)
                            .Add("horizons_s", fidelity.horizons)
                            .Add("models", models)
                            .str()
                            .c_str());
    return 0;
  }
  std::printf("hmpc bench fidelity %s: a %.1f s lockstep run (seed %u, no pushes%s), %d windows every %.2f s, "
              "planning step %g s\n",
              scenario->name.c_str(), *request.seconds, request.seed, outcome.result.fell ? ", fell" : "", windows,
              fidelity.every, fidelity.step);
  std::printf("  divergence from the robot (m, median and max): torso after 0.1, 0.25, 0.5 s; the worse foot after "
              "the same\n");
  std::fputs(table.c_str(), stdout);
  return 0;
}

}  // namespace hmpc
