// Small models and behavior libraries for planner tests: a pendulum and a cart-pole.
#pragma once

#include <string>

#include "runtime/cost/behavior_library.h"
#include "runtime/cost/cost_snapshot.h"
#include "runtime/model/robot_models.h"
#include "runtime/scenario/scenario.h"

namespace hmpc {
namespace test {

/// Writes `xml` to a fresh file under the system's temporary folder and returns its path.
std::string WriteTemporaryModel(const std::string& name, const std::string& xml);

/// A 1 kg, 0.5 m pendulum hanging at qpos 0 with a torque-limited motor (too weak to lift it directly).
extern const char* const kPendulumXml;
/// A cart-pole: slider "cart" and hinge "pole" (0 = up), force-limited cart motor.
extern const char* const kCartPoleXml;

/// Swing-up costs: residuals of the angle from upright (cosine and sine), velocities and controls, quadratic norms.
const BehaviorLibrary& PendulumLibrary();
const BehaviorLibrary& CartPoleLibrary();

/// A planning snapshot of `library` in cost `cost` (entered at `entered`) with the declared weights of every
/// cost and the default parameters.
CostSnapshot DefaultSnapshot(const BehaviorLibrary& library, int cost, double entered = 0);

/// The library compiled into the program from behaviors/NAME.yaml; fails the test when there is none.
const BehaviorLibrary& CompiledLibrary(const std::string& name);

/// The built-in scenario from behaviors/scenarios/NAME.yaml; fails the test when there is none or it does not
/// check.
const Scenario& BuiltinScenario(const std::string& name);

/// The file of `library`'s robot model, found on the model search path; fails the test when there is none.
std::string RobotModelPath(const BehaviorLibrary& library);

/// `library`'s planning model (default PlanningModelOptions); fails the test when it does not load.
UniqueModel LibraryPlanningModel(const BehaviorLibrary& library);

}  // namespace test
}  // namespace hmpc
