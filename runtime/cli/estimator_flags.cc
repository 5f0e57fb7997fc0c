#include "runtime/cli/estimator_flags.h"

#include "runtime/cli/robot_catalog.h"

namespace hmpc {

bool EstimatorFlagValues::Parse(const std::string& flag, ArgumentCursor& cursor) {
  if (flag == "--calibration-seconds") {
    options.calibration_seconds = cursor.Number(flag, 0.01, 60);
  } else if (flag == "--contact-velocity-noise") {
    options.contact_velocity_noise = cursor.Number(flag, 0.001, 1);
  } else if (flag == "--silence-ms") {
    silence_ms = cursor.Number(flag, 10, 60000);
  } else {
    return false;
  }
  return true;
}

std::vector<std::string> EstimatorFlags() { return {"--calibration-seconds", "--contact-velocity-noise", "--silence-ms"}; }

std::vector<std::string> EstimatorModelFlags() { return {"--calibration-seconds", "--contact-velocity-noise"}; }

SensorSpec SensorsOfRobot(const std::string& model_file) {
  const RobotDescription* robot = FindRobotDescription(model_file);
  return robot != nullptr ? robot->sensors : SensorSpec();
}

}  // namespace hmpc
