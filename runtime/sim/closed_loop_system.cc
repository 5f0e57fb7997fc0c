#include "runtime/sim/closed_loop_system.h"

#include "runtime/model/model_search_path.h"

namespace hmpc {

std::unique_ptr<ClosedLoopSystem> BuildClosedLoopSystem(const BehaviorLibrary& library,
                                                        const ClosedLoopSystemOptions& options,
                                                        std::string* error) {
  auto system = std::make_unique<ClosedLoopSystem>();
  const std::string file = options.robot_model.empty() ? library.robot_model : options.robot_model;
  if (!ResolveModelPath(file, &system->robot_path, error)) return nullptr;
  if (!options.with_agent && !options.with_robot) {
    *error = "a system needs an agent or a robot";
    return nullptr;
  }
  if (options.with_agent) {
    system->planning_model = LoadPlanningModel(system->robot_path, library, options.planning_model, error);
    if (!system->planning_model) return nullptr;
    system->agent = MpcAgent::Create(system->planning_model.get(), library, options.planner, error);
    if (!system->agent) return nullptr;
  }
  if (!options.with_robot) return system;
  UniqueModel simulation = LoadSimulationModel(system->robot_path, options.simulation_model, error);
  if (!simulation) return nullptr;
  const mjModel* plan = system->planning_model.get();
  if (plan && (simulation->nq != plan->nq || simulation->nv != plan->nv || simulation->nu != plan->nu ||
               simulation->na != plan->na)) {
    *error = "the simulation and planning models differ in their state or control layout";
    return nullptr;
  }
  system->robot = std::make_unique<SimulatedRobot>(std::move(simulation), options.push_body);
  return system;
}

}  // namespace hmpc
