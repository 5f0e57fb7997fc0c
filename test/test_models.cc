#include "test/test_models.h"

#include <stdexcept>

#include "runtime/cli/scenario_catalog.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <utility>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "runtime/cost/compiled_behaviors.h"
#include "runtime/model/model_search_path.h"

namespace hmpc {
namespace test {

std::string WriteTemporaryModel(const std::string& name, const std::string& xml) {
  const char* tmp = std::getenv("TMPDIR");
  std::string dir = std::string(tmp ? tmp : "/tmp") + "/hmpc-test-XXXXXX";
  if (!mkdtemp(&dir[0])) return "";
  const std::string path = dir + "/" + name;
  std::ofstream(path) << xml;
  return path;
}

const char* const kPendulumXml = R"(
<mujoco model="pendulum">
  <option timestep="0.01"/>
  <worldbody>
    <body name="pole" pos="0 0 1">
      <joint name="hinge" type="hinge" axis="0 1 0" damping="0.05"/>
      <geom type="capsule" fromto="0 0 0 0 0 -0.5" size="0.02" mass="0"/>
      <geom type="sphere" pos="0 0 -0.5" size="0.05" mass="1"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="torque" joint="hinge" gear="1" ctrllimited="true" ctrlrange="-2 2"/>
  </actuator>
</mujoco>
)";

const char* const kCartPoleXml = R"(
<mujoco model="cartpole">
  <option timestep="0.01"/>
  <worldbody>
    <body name="cart" pos="0 0 1">
      <joint name="slider" type="slide" axis="1 0 0" damping="0.1"/>
      <geom type="box" size="0.1 0.05 0.05" mass="1"/>
      <body name="pole">
        <joint name="pole" type="hinge" axis="0 1 0" damping="0.01"/>
        <geom type="capsule" fromto="0 0 0 0 0 0.6" size="0.02" mass="0.1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="push" joint="slider" gear="10" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
)";

namespace {

TermDefinition Quadratic(const char* name, int offset, int dim, double weight) {
  TermDefinition t;
  t.name = name;
  t.residual_offset = offset;
  t.dim = dim;
  t.norm.type = NormType::kQuadratic;
  t.weight = weight;
  t.weight_max = 1e6;
  return t;
}

// Pendulum: qpos 0 hangs down, pi is upright; periodic in the angle, so either way round is fine.
void PendulumResidual(const mjModel*, mjData* d, const ResidualContext&, double* r) {
  r[0] = 1 + std::cos(d->qpos[0]);
  r[1] = std::sin(d->qpos[0]);
  r[2] = d->qvel[0];
  r[3] = d->ctrl[0];
}

// Cart-pole: pole qpos 0 is upright, pi hangs down; cart back to 0.
void CartPoleResidual(const mjModel*, mjData* d, const ResidualContext&, double* r) {
  r[0] = d->qpos[0];
  r[1] = 1 - std::cos(d->qpos[1]);
  r[2] = std::sin(d->qpos[1]);
  r[3] = d->qvel[0];
  r[4] = d->qvel[1];
  r[5] = d->ctrl[0];
}

// A library of quadratic terms, one residual row each, under the given cost names (all with the same terms).
BehaviorLibrary QuadraticLibrary(const char* name, ResidualFunction residual,
                                 const std::vector<std::pair<const char*, double>>& terms,
                                 const std::vector<const char*>& cost_names) {
  BehaviorLibrary l;
  l.name = name;
  l.residual_dim = static_cast<int>(terms.size());
  l.residual = residual;
  for (const char* cost_name : cost_names) {
    CostDefinition cost;
    cost.name = cost_name;
    for (size_t k = 0; k < terms.size(); k++) {
      cost.terms.push_back(Quadratic(terms[k].first, static_cast<int>(k), 1, terms[k].second));
    }
    l.costs.push_back(cost);
  }
  l.default_cost = cost_names.front();
  return l;
}

}  // namespace

const BehaviorLibrary& PendulumLibrary() {
  static const BehaviorLibrary library = QuadraticLibrary(
      "pendulum", PendulumResidual, {{"angle_cos", 10}, {"angle_sin", 10}, {"velocity", 0.1}, {"torque", 0.01}},
      {"up", "down"});
  return library;
}

const BehaviorLibrary& CartPoleLibrary() {
  static const BehaviorLibrary library = QuadraticLibrary(
      "cartpole", CartPoleResidual,
      {{"cart", 1}, {"pole_cos", 50}, {"pole_sin", 5}, {"cart_velocity", 0.1}, {"pole_velocity", 0.05}, {"force", 0.1}},
      {"balance"});
  return library;
}

CostSnapshot DefaultSnapshot(const BehaviorLibrary& library, int cost, double entered) {
  CostSnapshot snapshot;
  snapshot.cost_index = cost;
  snapshot.cost_entered_time = entered;
  snapshot.parameters = library.DefaultParameters();
  snapshot.weights = library.DefaultWeights();
  return snapshot;
}

const BehaviorLibrary& CompiledLibrary(const std::string& name) {
  for (const BehaviorLibrary* library : CompiledBehaviors()) {
    if (library->name == name) return *library;
  }
  FAIL("no compiled-in behavior library '" << name << "'");
  throw std::logic_error("unreachable");
}

std::string RobotModelPath(const BehaviorLibrary& library) {
  std::string path, error;
  if (!ResolveModelPath(library.robot_model, &path, &error)) FAIL(error);
  return path;
}

UniqueModel LibraryPlanningModel(const BehaviorLibrary& library) {
  std::string error;
  UniqueModel model = LoadPlanningModel(RobotModelPath(library), library, PlanningModelOptions(), &error);
  INFO(error);
  REQUIRE(model);
  return model;
}

}  // namespace test
}  // namespace hmpc

namespace hmpc {
namespace test {

const Scenario& BuiltinScenario(const std::string& name) {
  INFO(BuiltinScenarioErrors());
  for (const Scenario& s : BuiltinScenarios()) {
    if (s.name == name) return s;
  }
  FAIL("no built-in scenario '" << name << "' (valid: " << BuiltinScenarioNames() << ")");
  throw std::logic_error("unreachable");
}

}  // namespace test
}  // namespace hmpc
