// A foot that slips (issue 40's fault case): the right foot stands on a patch of ice in the simulated robot's
// ground, the pushes make it slide, and the estimator must see the slide, say so, and never pass on a confident
// state far from the truth. The planner does not know about the ice.
#include <cmath>
#include <set>
#include <string>

#include <catch2/catch.hpp>

#include "runtime/cli/robot_catalog.h"
#include "runtime/model/robot_models.h"
#include "runtime/sim/run_builder.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

// What the simulation and the estimator did over a run of stand-ice.
struct SlipRun {
  double slide_speed_max = 0;  // m/s: the fastest a robot point touching the ice slid along it
  double sliding_seconds = 0;  // robot time some point on the ice slid faster than the estimator's slip_velocity
  long sliding_steps = 0, sliding_confident = 0;  // steps sliding so, and those the estimate was confident in
  long slips_while_sliding = 0;  // the estimator's refusals of a slipping contact during those steps
  std::set<std::string> faults;  // every fault the estimator named
  RunOutcome outcome;
};

// N: a contact pressed this hard carries weight (a foot brushing the ice is not standing on it).
constexpr double kLoaded = 20;

// The fastest a robot point in contact with a ground patch, loaded, moves along the ground (its velocity from
// the body's Jacobian at the contact point).
double PatchSlideSpeed(const mjModel* m, const mjData* d, std::vector<double>* jacp) {
  double fastest = 0;
  for (int c = 0; c < d->ncon; c++) {
    const mjContact& contact = d->contact[c];
    const bool patch1 = IsGroundPatch(m, contact.geom1), patch2 = IsGroundPatch(m, contact.geom2);
    if (patch1 == patch2) continue;
    double force[6];
    mj_contactForce(m, d, c, force);
    if (force[0] < kLoaded) continue;
    const int body = m->geom_bodyid[patch1 ? contact.geom2 : contact.geom1];
    mj_jac(m, d, jacp->data(), nullptr, contact.pos, body);
    double v[2] = {0, 0};
    for (int k = 0; k < 2; k++) {
      for (int j = 0; j < m->nv; j++) v[k] += (*jacp)[k * m->nv + j] * d->qvel[j];
    }
    fastest = std::max(fastest, std::hypot(v[0], v[1]));
  }
  return fastest;
}

// The robot starts unperturbed (seed 0), its right foot on the ice; `sensor_seed` draws the sensors' bias and
// noise.
SlipRun RunOnIce(unsigned sensor_seed, bool shadow) {
  const Scenario& scenario = test::BuiltinScenario("stand-ice");
  const BehaviorLibrary& library = test::CompiledLibrary(scenario.behavior);
  RunRequest request;
  request.planner.threads = 1;  // two tests share the two cores; a lockstep outcome does not depend on threads
  request.seed = 0;
  std::string error;
  REQUIRE(FindLibraryRobot(library, "", &request.robot_description, &error));
  REQUIRE(request.robot_description);
  EstimationSetup setup;
  setup.sensors = request.robot_description->sensors;
  setup.seed = sensor_seed;
  setup.shadow = shadow;
  request.estimation = setup;
  const double slip_velocity = setup.estimator.slip_velocity;
  std::unique_ptr<Run> run = BuildRun(scenario, library, request, &error);
  INFO(error);
  REQUIRE(run);
  const mjModel* m = run->system->robot->model();
  std::vector<double> jacp(3 * m->nv);
  SlipRun out;
  long last_slips = 0;
  out.outcome = RunScenario(
      *run,
      [&](const mjData* d) {
        const EstimateStatus& status = run->estimated_state->status();
        if (*status.fault) out.faults.insert(status.fault);
        const double speed = PatchSlideSpeed(m, d, &jacp);
        out.slide_speed_max = std::max(out.slide_speed_max, speed);
        if (speed > slip_velocity && status.calibrated) {
          out.sliding_seconds += m->opt.timestep;
          out.sliding_steps++;
          out.sliding_confident += status.confident;
          out.slips_while_sliding += status.slips - last_slips;
        }
        last_slips = status.slips;
      },
      nullptr);
  return out;
}

// The fastest slide, its length and the estimator's view of it, for the test's message.
std::string Describe(const SlipRun& r) {
  const EstimationReport& e = *r.outcome.estimation;
  return "the ice slid up to " + std::to_string(r.slide_speed_max) + " m/s, " + std::to_string(r.sliding_seconds) +
         " s over slip_velocity; " + std::to_string(r.slips_while_sliding) + " slipping contacts refused then, " +
         std::to_string(r.sliding_confident) + " of " + std::to_string(r.sliding_steps) +
         " sliding steps confident; velocity error max " + std::to_string(e.velocity_max) + " m/s, of a confident " +
         "estimate " + std::to_string(e.confident_velocity_max) + "; fell " + std::to_string(r.outcome.result.fell);
}

}  // namespace

TEST_CASE("a foot slipping on ice: the estimator refuses its contact, says so and is not confident meanwhile",
          "[closed_loop][estimate][slip]") {
  // Beside the true state: the robot's path is the planner's on the truth (it stays up), the estimator watches.
  const SlipRun r = RunOnIce(1, true);
  REQUIRE(r.outcome.estimation);
  const EstimationReport& e = *r.outcome.estimation;
  INFO(Describe(r));
  CHECK_FALSE(r.outcome.result.fell);
  CHECK(r.sliding_seconds > 0.2);  // the pushes make the right foot slide on the ice
  CHECK(r.slips_while_sliding > 0);
  CHECK(r.faults.count("a contact slips: its no-slip prior is refused") == 1);
  CHECK(r.sliding_confident * 20 < r.sliding_steps);
  CHECK(e.velocity_max > 0.2);  // the slide did mislead the estimate for a while ...
  CHECK(e.confident_velocity_max < 0.075);  // ... but never while it said it was confident
  CHECK(e.status.refused_readings == 0);
}

TEST_CASE("a foot slipping on ice, on the estimate: whatever becomes of the robot, no confident estimate is off",
          "[closed_loop][estimate][slip]") {
  // Whether the planner on the estimate keeps the robot up on the ice depends on the sensors' draw
  // (BENCHMARKS.md); the confidence stays honest either way.
  const SlipRun r = RunOnIce(1, false);
  REQUIRE(r.outcome.estimation);
  INFO(Describe(r));
  CHECK(r.slips_while_sliding > 0);
  CHECK(r.outcome.estimation->confident_velocity_max < 0.075);
}

}  // namespace hmpc
