// `hmpc bench plan --scenario NAME`: the planner's iteration cost in a scenario, with its own settings, from its
// own states: every iteration of a lockstep run of the scenario, timed.
#include <cstdio>
#include <string>
#include <vector>

#include "runtime/cli/behavior_selection.h"
#include "runtime/cli/commands.h"
#include "runtime/cli/planner_flags.h"
#include "runtime/cli/robot_catalog.h"
#include "runtime/cli/scenario_catalog.h"
#include "runtime/cli/usage_error.h"
#include "runtime/sim/run_builder.h"
#include "runtime/util/json_writer.h"
#include "runtime/util/statistics.h"

namespace hmpc {

int BenchScenarioCommand(const std::string& name, const PlannerFlagValues& flags, double seconds, bool json) {
  std::string error;
  const std::optional<Scenario> scenario = FindScenario(name, &error);
  if (!scenario) throw UsageError("bench plan: --scenario: " + error);
  const SelectedBehaviors behaviors = SelectBehaviors(scenario->behavior, "", &error);
  if (!behaviors.library) {
    std::fprintf(stderr, "hmpc bench plan: error: %s\n", error.c_str());
    return 1;
  }
  RunRequest request;
  request.planner = flags.settings();
  request.seconds = seconds;
  request.seed = 1;
  if (!FindLibraryRobot(*behaviors.library, flags.robot_description(), &request.robot_description, &error)) {
    std::fprintf(stderr, "hmpc bench plan: error: %s\n", error.c_str());
    return 1;
  }
  std::unique_ptr<Run> run = BuildRun(*scenario, *behaviors.library, request, &error);
  if (!run) {
    std::fprintf(stderr, "hmpc bench plan: error: %s\n", error.c_str());
    return 1;
  }
  MpcAgent& agent = *run->system->agent;
  const RunOutcome outcome = RunScenario(*run, nullptr, nullptr);
  // The loop's iterations, the warm-up's left out (it plans from the initial state until nothing improves).
  const ClosedLoopResult& r = outcome.result;
  const std::vector<double>& total = r.iteration_ms;
  const std::vector<double>& rollout = r.rollout_ms;
  const std::vector<double>& derivatives = r.derivatives_ms;
  const std::vector<double>& backward = r.backward_ms;
  const std::vector<double>& line_search = r.line_search_ms;
  if (total.empty()) {
    std::fprintf(stderr, "hmpc bench plan: error: the run planned no iteration after its warm-up\n");
    return 1;
  }
  const int threads = agent.planner().threads();
  const double fd_floor = agent.BareFiniteDifferenceMs() / threads;
  const char* contacts = PlanningContactsName(run->planning_model.contacts);
  if (json) {
    std::printf("%s\n", JsonObject()
                            .Add("scenario", scenario->name)
                            .Add("planning_contacts", contacts)
                            .Add("seconds", seconds)
                            .Add("threads", threads)
                            .Add("iterations", static_cast<int>(total.size()))
                            .Add("fell", outcome.result.fell)
                            .Add("iteration_ms", JsonObject()
                                                     .Add("median", Median(total))
                                                     .Add("p10", Quantile(total, 0.1))
                                                     .Add("p90", Quantile(total, 0.9)))
                            .Add("phase_median_ms", JsonObject()
                                                        .Add("rollout_ms", Median(rollout))
                                                        .Add("derivatives_ms", Median(derivatives))
                                                        .Add("backward_ms", Median(backward))
                                                        .Add("line_search_ms", Median(line_search)))
                            .Add("fd_floor_ms", fd_floor)
                            .str()
                            .c_str());
    return 0;
  }
  std::printf("hmpc bench plan --scenario %s: %s contacts, %d threads, %zu iterations of a %.1f s lockstep run "
              "(seed 1%s), %s\n",
              scenario->name.c_str(), contacts, threads, total.size(), seconds, outcome.result.fell ? ", fell" : "",
              DescribeTuning(run->planner).c_str());
  std::printf("  iteration      median %6.2f ms  p10 %6.2f  p90 %6.2f\n", Median(total), Quantile(total, 0.1),
              Quantile(total, 0.9));
  std::printf("  phases         rollout %.2f, derivatives %.2f, backward %.2f, line search %.2f ms (medians)\n",
              Median(rollout), Median(derivatives), Median(backward), Median(line_search));
  std::printf("  fd floor       %6.2f ms (every knot of the last nominal, one thread, over %d threads)\n", fd_floor,
              threads);
  return 0;
}

}  // namespace hmpc
