// The standing cost of the core issue, written by hand against the cost interface: the oracle that the
// compiled behaviors/stand.yaml must reproduce (test_compiled_stand.cc). It is not part of the runtime.
#pragma once

#include "runtime/cost/behavior_library.h"

namespace hmpc {
namespace test {

/// A behavior library with one cost, "stand", for the MuJoCo humanoid: the common terms (joint torques, joint
/// velocities, pelvis angular velocity, head acceleration) and the standing terms.
const BehaviorLibrary& ReferenceStandLibrary();

}  // namespace test
}  // namespace hmpc
