// The state estimator's flags, one parser for the commands that run it: `hmpc estimate` (alone), `hmpc control
// --estimate` (inside the controller), `hmpc run --estimate` and `hmpc bench estimate`.
#pragma once

#include <string>
#include <vector>

#include "runtime/cli/usage_error.h"
#include "runtime/estimation/state_estimator.h"
#include "runtime/model/sensor_spec.h"

namespace hmpc {

struct EstimatorFlagValues {
  EstimatorOptions options;
  /// Sensors silent this long are said (a robot in lockstep waits for its planner: hmpc up gives it longer).
  double silence_ms = 100;

  /// When `flag` is one of EstimatorFlags(), reads its value from `cursor` and returns true; otherwise returns
  /// false and consumes nothing. A value out of range is a UsageError naming the flag.
  bool Parse(const std::string& flag, ArgumentCursor& cursor);
  /// The same for EstimatorModelFlags() only (the commands with no bus to watch: hmpc run, hmpc bench estimate).
  bool ParseModel(const std::string& flag, ArgumentCursor& cursor) { return flag != "--silence-ms" && Parse(flag, cursor); }
};

/// The flags EstimatorFlagValues takes: --calibration-seconds, --contact-velocity-noise, --silence-ms.
std::vector<std::string> EstimatorFlags();
/// Those of them that set the estimator itself (not how its process watches the bus): --calibration-seconds,
/// --contact-velocity-noise. `hmpc run` and `hmpc bench estimate` take these.
std::vector<std::string> EstimatorModelFlags();

/// The sensors the robot's description for `model_file` declares (the seed's set when it has none).
SensorSpec SensorsOfRobot(const std::string& model_file);

}  // namespace hmpc
