// Scheduled pushes: horizontal forces on a body of the simulated robot.
#pragma once

#include <string>
#include <vector>

namespace hmpc {

/// A force of `force` newtons along the horizontal direction (dx, dy) (world frame, normalized when applied)
/// on the robot's torso, from `time` for `duration` seconds.
struct Push {
  double force = 0;
  double time = 0;
  double duration = 0.1;
  double dx = 1, dy = 0;
};

/// Parses FORCE_N@TIME_S[:DURATION_S][:DX,DY], e.g. "150@2.0:0.1:0,1". False and why on bad input.
bool ParsePush(const std::string& text, Push* push, std::string* why);

/// A periodic schedule (a scenario's `pushes: {every, force, duration}`): one push every `every` seconds from
/// `every` on, while it starts at least half a second before `seconds`, of `force` newtons for `duration`
/// seconds, each from a horizontal direction drawn from `seed` (so a seed reproduces the schedule).
std::vector<Push> PeriodicPushSchedule(double seconds, double every, double force, double duration, unsigned seed);

}  // namespace hmpc
