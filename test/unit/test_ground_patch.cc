// Ground patches of the simulated robot's model: a foot on a patch touches it with the patch's friction, not
// the floor's or the robot's, and the friction scale of the model leaves the patch alone.
#include <cstring>
#include <string>

#include <catch2/catch.hpp>

#include "runtime/model/robot_models.h"
#include "runtime/sim/simulated_robot.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

// The sliding friction of every contact between the robot and a geom named `name`, standing unperturbed.
std::vector<double> ContactFriction(const SimulationModelOptions& options, const char* name) {
  std::string error;
  UniqueModel m = LoadSimulationModel(test::RobotModelPath(test::CompiledLibrary("stand")), options, &error);
  INFO(error);
  REQUIRE(m);
  const int geom = mj_name2id(m.get(), mjOBJ_GEOM, name);
  REQUIRE(geom >= 0);
  SimulatedRobot robot(std::move(m), "torso");
  robot.ResetStanding(0);
  std::vector<double> friction;
  const mjData* d = robot.data();
  for (int c = 0; c < d->ncon; c++) {
    if (d->contact[c].geom1 == geom || d->contact[c].geom2 == geom) friction.push_back(d->contact[c].friction[0]);
  }
  return friction;
}

}  // namespace

TEST_CASE("ground patch: the right foot on ice touches it with the ice's friction", "[ground_patch]") {
  // Without a patch, the feet touch the floor with the larger of the two geoms' friction (the floor's 1).
  const std::vector<double> floor = ContactFriction(SimulationModelOptions(), "floor");
  REQUIRE(floor.size() >= 2);
  for (double f : floor) CHECK(f == 1.0);

  // The unperturbed right foot stands at y = -0.09: a patch under it alone takes its contacts.
  SimulationModelOptions options;
  options.friction_scale = 0.5;  // scales the floor and the robot, not the patch
  options.ground_patches.push_back({0.03, -0.11, 0.3, 0.09, 0.05});
  const std::vector<double> ice = ContactFriction(options, "hmpc_ground_patch_0");
  REQUIRE(ice.size() >= 1);
  for (double f : ice) CHECK(f == Approx(0.05));
  const std::vector<double> rest = ContactFriction(options, "floor");
  REQUIRE(rest.size() >= 1);  // the left foot, still on the floor, its friction scaled
  for (double f : rest) CHECK(f == Approx(0.5));
}

TEST_CASE("ground patch: a robot file that does not load is an error, not a crash", "[ground_patch]") {
  SimulationModelOptions options;
  options.ground_patches.push_back({0, 0, 1, 1, 0.05});
  std::string error;
  const UniqueModel m = LoadSimulationModel("/nonexistent/robot.xml", options, &error);
  CHECK_FALSE(m);
  CHECK(error.find("cannot load model") != std::string::npos);
}

}  // namespace hmpc
