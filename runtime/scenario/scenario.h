// A scenario of `hmpc run` (section V of the seed), as a scenario file declares it (spec/scenario.md): the
// behavior library and cost a run starts in, how the robot starts, the pushes, the operator's commands over
// time, the planner settings, the duration, and the measure with its pass bounds.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "runtime/agent/agent_command.h"
#include "runtime/model/ground_patch.h"
#include "runtime/planner/ilqg/planner_settings.h"
#include "runtime/scenario/scenario_measure.h"
#include "runtime/sim/push.h"

namespace hmpc {

/// Pushes every `every` seconds from `every` on, until half a second before the end, of `force` newtons for
/// `duration` seconds, each from a horizontal direction drawn from the run's seed.
struct PeriodicPushes {
  double every = 2;
  double force = 50;
  double duration = 0.1;
};

struct Scenario {
  enum class Start { kStanding, kLyingOnBack, kLyingOnFront };

  std::string name;         ///< the file's stem
  std::string source;       ///< the file it was read from (behaviors/scenarios/NAME.yaml for the built-in ones)
  std::string description;
  std::string behavior;     ///< the compiled-in behavior library
  std::string start_cost;   ///< empty: the library's default cost
  Start start = Start::kStanding;
  double seconds = 10;
  std::optional<PeriodicPushes> periodic_pushes;
  std::vector<Push> pushes;  ///< pushes at fixed times and directions (besides periodic_pushes)
  std::vector<ScheduledCommand> commands;
  std::vector<GroundPatch> ground_patches;  ///< the simulated robot's ground only (the planner knows none)
  PlannerSettings planning;  ///< over the robot's defaults and the behavior's; flags apply over it
  ScenarioMeasure::Kind measure = ScenarioMeasure::Kind::kNone;
  std::vector<double> target;  ///< the point the measure refers to (goal, look-at point, hand target)
  std::vector<PassBound> pass;

  /// The pushes of a run of `seconds` with `seed`: the fixed ones, then the periodic schedule's.
  std::vector<Push> PushesFor(double run_seconds, unsigned seed) const;
};

}  // namespace hmpc
