// What a robot's sensors are and how they err (spec/robot.md, `sensors:`), as the simulated robot models them.
#pragma once

#include <string>
#include <vector>

namespace hmpc {

/// The seed's sensor set (section II-A): an IMU with drift-free orientation and angular velocity and an
/// accelerometer with Gaussian noise and a constant bias; joint encoders (position and velocity); the normal
/// contact force under each foot. Noise figures are standard deviations per axis.
struct SensorSpec {
  std::string imu_body = "pelvis";        ///< the body the IMU is fixed to (at its origin, in its frame)
  double accel_noise = 0.05;              ///< m/s^2, white, per reading
  double accel_bias = 0.1;                ///< m/s^2: each axis's constant bias is drawn once per seed with this spread
  double gyro_noise = 0;                  ///< rad/s (0: the seed's drift-free angular velocity)
  double encoder_position_noise = 0;      ///< rad (0: the seed's noise-free potentiometers)
  double encoder_velocity_noise = 0;      ///< rad/s
  double outlier_probability = 0;         ///< per reading: the accelerometer spikes (the seed's Gazebo/ODE artefact)
  double outlier_magnitude = 5;           ///< m/s^2 added to one axis by a spike
  std::vector<std::string> feet = {"right_foot", "left_foot"};  ///< bodies whose contact force is measured
};

}  // namespace hmpc
