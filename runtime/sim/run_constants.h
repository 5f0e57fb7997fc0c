// Constants every way of running the robot shares (`hmpc run`, the LCM processes, replay, benchmarks, tests).
#pragma once

namespace hmpc {

/// Planning iterations from the initial state before the first policy is followed (the robot waits): a policy
/// planned from scratch is not worth following, and the warm-up touches every buffer of the hot path.
constexpr int kWarmupIterations = 20;

/// The robot has fallen when its torso goes below this height (m) after having been above it, so that a get-up
/// from the floor counts a fall only once the robot has been up.
constexpr double kFallHeight = 0.8;

/// Lockstep: the robot time one planning iteration takes unless a scenario or flag says otherwise (s).
constexpr double kDefaultLockstepIteration = 0.02;

}  // namespace hmpc
