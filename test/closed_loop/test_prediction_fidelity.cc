// Prediction fidelity: each planning contact model rolled forward open-loop from the states of a lockstep shuffle,
// under the controls the robot applied, stays near what the simulated robot did (loose bounds: the figures are
// benchmarks, `hmpc bench fidelity`, BENCHMARKS.md).
#include <catch2/catch.hpp>

#include "runtime/cli/robot_catalog.h"
#include "runtime/sim/prediction_fidelity.h"
#include "runtime/sim/run_builder.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

TEST_CASE("prediction fidelity: both planning contact models follow the shuffling robot open-loop",
          "[closed_loop][prediction_fidelity]") {
  const Scenario& scenario = test::BuiltinScenario("shuffle");
  const BehaviorLibrary& library = test::CompiledLibrary(scenario.behavior);
  RunRequest request;
  request.planner.threads = 1;
  request.seed = 1;
  request.seconds = 3;
  request.pushes = std::vector<Push>();
  std::string error;
  REQUIRE(FindLibraryRobot(library, "", &request.robot_description, &error));
  std::unique_ptr<Run> run = BuildRun(scenario, library, request, &error);
  INFO(error);
  REQUIRE(run);
  RecordedRun recorded;
  const mjModel* simulation = run->system->robot->model();
  const RunOutcome outcome = RunScenario(*run, [&](const mjData* d) { recorded.Append(simulation, d); }, nullptr);
  REQUIRE_FALSE(outcome.result.fell);
  CHECK(recorded.rows() == 3000);

  for (PlanningContacts contacts : {PlanningContacts::kMujoco, PlanningContacts::kSmooth}) {
    INFO(PlanningContactsName(contacts));
    PlanningModelOptions options;
    REQUIRE(ResolvePlanningContacts(library, contacts, &options, &error));
    UniqueModel planning = LoadPlanningModel(run->system->robot_path, library, options, &error);
    REQUIRE(planning);
    FidelityResult r;
    REQUIRE(MeasurePredictionFidelity(planning.get(), simulation, recorded, FidelityOptions(), &r, &error));
    CHECK(r.windows == 8);  // from 0.5 s every 0.25 s, each 0.5 s long, inside 3 s
    REQUIRE(r.horizons.size() == 3);
    // The divergence grows with the horizon, and stays within a few centimetres at the first knots.
    CHECK(r.torso_median[0] <= r.torso_median[2]);
    CHECK(r.torso_median[0] < 0.02);
    CHECK(r.torso_median[2] < (contacts == PlanningContacts::kMujoco ? 0.1 : 0.2));
    CHECK(r.feet_median[1] < (contacts == PlanningContacts::kMujoco ? 0.05 : 0.1));
  }
}

TEST_CASE("prediction fidelity: a window with a push in it is not compared, and a short run says so",
          "[prediction_fidelity]") {
  UniqueModel m = test::LibraryPlanningModel(test::CompiledLibrary("humanoid"));
  RecordedRun run;
  UniqueData d(mj_makeData(m.get()));
  m->opt.timestep = 0.001;
  for (int i = 0; i < 1200; i++) {
    d->time = 0.001 * (i + 1);
    d->xfrc_applied[6 + 2] = i == 700 ? 50 : 0;  // the torso pushed once, at 0.7 s
    run.Append(m.get(), d.get());
  }
  FidelityOptions options;
  options.horizons = {0.1};
  options.every = 0.1;
  FidelityResult r;
  std::string error;
  REQUIRE(MeasurePredictionFidelity(m.get(), m.get(), run, options, &r, &error));
  // Windows start at 0.5, ..., 1.0 s (0.1 s long); the ones holding 0.7 s (0.6 and 0.7) are left out.
  CHECK(r.windows == 4);
  RecordedRun short_run;
  for (int i = 0; i < 100; i++) short_run.Append(m.get(), d.get());
  CHECK_FALSE(MeasurePredictionFidelity(m.get(), m.get(), short_run, options, &r, &error));
  CHECK_THAT(error, Catch::Contains("too short"));
}

}  // namespace
}  // namespace hmpc
