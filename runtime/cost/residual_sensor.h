// Residuals as MuJoCo user sensors: the seed's trick of augmenting the dynamics with the residual, so that
// mjd_transitionFD returns the residual Jacobians together with the dynamics Jacobians.
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

#include "runtime/cost/behavior_library.h"

namespace hmpc {

/// Name of the user sensor that holds the residual vector in a planning model.
constexpr const char* kResidualSensorName = "hmpc_residual";

/// Binds the residual code of `library` to model `m` (a planning model or a copy of one): from then on,
/// MuJoCo's sensor callback fills the residual sensor of every mjData of `m`. `ids` are the resolved
/// object ids of library.objects. Registration takes a lock; the callback never does. The library and
/// `m` must outlive the registration (see UnbindResidual).
void BindResidual(const mjModel* m, const BehaviorLibrary& library, std::vector<int> ids);

/// Removes the binding of `m` (call before deleting the model).
void UnbindResidual(const mjModel* m);

/// Resolves library.objects in `m`; on failure returns false and names the missing object in `why`.
bool ResolveObjects(const mjModel* m, const BehaviorLibrary& library, std::vector<int>* ids, std::string* why);

/// Address of the residual in mjData::sensordata, or -1 when `m` has no residual sensor.
int ResidualAddress(const mjModel* m);

}  // namespace hmpc
