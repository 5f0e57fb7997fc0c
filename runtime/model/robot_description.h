// A robot's planning description (spec/robot.md): what the planner's model of the robot adds to the robot's
// MJCF file: its smooth planning contacts, and the sensors the simulated robot reports.
#pragma once

#include <string>

#include "runtime/model/sensor_spec.h"
#include "runtime/model/smooth_contact.h"

namespace hmpc {

struct RobotDescription {
  std::string name;    ///< the file's stem
  std::string file;    ///< the file, for messages
  std::string model;   ///< the MJCF file it describes, as behaviors name it in `robot:`
  PlanningContacts contacts = PlanningContacts::kMujoco;  ///< the planning contacts a run uses by default
  SmoothContactModel smooth;  ///< empty geoms when the description declares no smooth contacts
  SensorSpec sensors;         ///< the robot's sensors (the defaults where `sensors:` is absent or silent)
};

}  // namespace hmpc
