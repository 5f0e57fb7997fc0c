// Everything a closed loop in simulation needs, built from a behavior library: the two models, the agent and
// the simulated robot.
#pragma once

#include <memory>
#include <string>

#include "runtime/agent/mpc_agent.h"
#include "runtime/model/robot_models.h"
#include "runtime/sim/simulated_robot.h"

namespace hmpc {

struct ClosedLoopSystemOptions {
  std::string robot_model;  ///< model file; empty means the library's robot_model
  IlqgOptions planner;
  PlanningModelOptions planning_model;
  SimulationModelOptions simulation_model;
  std::string push_body = "torso";
  bool with_robot = true;  ///< false: the planner alone (`hmpc plan`, `hmpc replay`), no simulation model
  bool with_agent = true;  ///< false: the robot alone (`hmpc sim`), no planning model and no agent
};

/// Owns the pieces; members are destroyed agent first, so nothing outlives what it points to.
struct ClosedLoopSystem {
  std::string robot_path;
  UniqueModel planning_model;
  std::unique_ptr<MpcAgent> agent;         ///< null when built without one
  std::unique_ptr<SimulatedRobot> robot;  ///< null when built without one
};

/// Resolves the model path, loads the models asked for, and builds agent and robot. Null and why on failure.
std::unique_ptr<ClosedLoopSystem> BuildClosedLoopSystem(const BehaviorLibrary& library,
                                                        const ClosedLoopSystemOptions& options,
                                                        std::string* error);

}  // namespace hmpc
