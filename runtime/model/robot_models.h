// The two models of a closed loop: the planner's (with residual sensors and smoothed contacts) and the
// simulated robot's. They are separate objects from the start.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "runtime/cost/behavior_library.h"
#include "runtime/model/ground_patch.h"
#include "runtime/model/robot_description.h"
#include "runtime/model/smooth_contact.h"

namespace hmpc {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using UniqueModel = std::unique_ptr<mjModel, ModelDeleter>;
using UniqueData = std::unique_ptr<mjData, DataDeleter>;

/// How the planning model differs from the robot file.
struct PlanningModelOptions {
  /// Which contact model the planner's dynamics use; kSmooth needs `smooth` (the robot's description).
  PlanningContacts contacts = PlanningContacts::kMujoco;
  /// The smooth contacts (PlanningContacts::kSmooth), from the robot's planning description.
  SmoothContactModel smooth;
  /// MuJoCo contacts' smoothing: every geom's solref time constant is raised to at least this (seconds).
  /// Softer contacts give the optimizer useful gradients; the simulated robot keeps its own.
  double contact_timeconst = 0.02;
  /// Integrator of the planning model. Semi-implicit Euler costs 40 % of MuJoCo 2.2's implicit integrator
  /// and stays stable at the knot steps of the default schedule (at most 0.04 s).
  int integrator = mjINT_EULER;
  /// Whether the robot's bodies collide with each other in the plan. Off by default (as in the seed's VRC
  /// setting): the planner then checks only contacts with the world, which is cheaper; the simulated robot
  /// keeps its self-collisions.
  bool self_collisions = false;
};

/// How the simulated robot's model differs from the robot file (the seed's model mismatch lives here).
struct SimulationModelOptions {
  double timestep = 0.001;  ///< 1 kHz physics
  double mass_scale = 1.0;  ///< multiplies every body mass and inertia
  double contact_timeconst = 0;  ///< when positive, every geom's solref time constant is set to this (s)
  double friction_scale = 1.0;   ///< multiplies every geom's sliding friction (not the patches')
  std::vector<GroundPatch> ground_patches;  ///< patches of the ground with a friction of their own
};

/// Sets options->contacts and options->smooth for a planning model of `robot_model`, described by `robot`
/// (null: it has no planning description): `choice` when given, else the description's default, else MuJoCo's
/// contacts. False and why when smooth contacts are asked of a robot whose description declares none.
bool ChoosePlanningContacts(const RobotDescription* robot, const std::string& robot_model,
                            std::optional<PlanningContacts> choice, PlanningModelOptions* options,
                            std::string* error);

/// Loads the robot file `robot_path` wrapped with one user sensor of library.residual_dim rows (the
/// residual vector) and userdata for the residual context; applies `options`. On failure returns null and
/// says why in `error`.
UniqueModel LoadPlanningModel(const std::string& robot_path, const BehaviorLibrary& library,
                              const PlanningModelOptions& options, std::string* error);

/// Loads the robot file as the simulated robot's model, with its ground patches (the robot file wrapped with
/// one box geom per patch, named hmpc_ground_patch_N).
UniqueModel LoadSimulationModel(const std::string& robot_path, const SimulationModelOptions& options,
                                std::string* error);

/// Whether geom `geom` of a simulation model is one of its ground patches.
bool IsGroundPatch(const mjModel* m, int geom);

/// A copy of `m` (for a planner worker that changes opt.timestep knot by knot).
UniqueModel CopyModel(const mjModel* m);

}  // namespace hmpc
