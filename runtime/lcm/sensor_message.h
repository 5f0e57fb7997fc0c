// The sensor message (lcmt_sensors): a SensorReading on the wire, read back with its sizes checked.
#pragma once

#include <cstdint>
#include <string>

#include "hmpc/lcmt_sensors.hpp"
#include "runtime/sim/robot_sensors.h"

namespace hmpc {

/// Fills `msg` from `reading`. Reuses the message's storage: after the first call it does not allocate.
void FillSensorMessage(const SensorReading& reading, bool held, int64_t sequence, int64_t utime, lcmt_sensors* msg);

/// Reads `msg` into `reading`. False, and why, when its sizes are not those of a robot with `joint_positions`
/// encoder positions, `joint_velocities` velocities and `feet` force sensors. Values are not checked here: the
/// estimator refuses a reading that is not finite or out of range, and counts it.
bool SensorReadingFromMessage(const lcmt_sensors& msg, int joint_positions, int joint_velocities, int feet,
                              SensorReading* reading, std::string* why);

}  // namespace hmpc
