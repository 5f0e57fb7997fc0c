// A patch of the simulated robot's ground with a friction of its own (ice, a wet tile): the seed's estimator
// must notice a foot that slips on one. The planning model never has patches: the planner assumes the ground
// it was told about, as on a real robot.
#pragma once

namespace hmpc {

/// An axis-aligned rectangle of ground, centred at (center_x, center_y), `half_x` by `half_y` either side,
/// whose sliding friction replaces the floor's there. It is a box `kGroundPatchThickness` high on the floor
/// (MuJoCo's geom priority gives its contacts the patch's friction, whatever the robot's geoms say).
struct GroundPatch {
  double center_x = 0, center_y = 0;
  double half_x = 0, half_y = 0;
  double friction = 1;
};

/// m: the patch's top above the floor (small beside a contact's penetration, so a foot steps on it unawares).
constexpr double kGroundPatchThickness = 0.0005;

}  // namespace hmpc
