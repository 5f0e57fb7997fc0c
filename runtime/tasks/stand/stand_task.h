// The seed's standing cost (sections V-A and V-B.1), written by hand against the cost interface. The
// behavior compiler must reproduce it exactly.
#pragma once

#include "runtime/cost/behavior_library.h"

namespace hmpc {

/// A behavior library with one cost, "stand", for the MuJoCo humanoid: the common terms (joint torques, joint
/// velocities, pelvis angular velocity, head acceleration) and the standing terms (static stability, face
/// forward, stand upright, stand height).
const BehaviorLibrary& StandBehaviorLibrary();

}  // namespace hmpc
