// The simulated robot's sensors: what a real robot would report instead of its exact state.
#pragma once

#include <mujoco/mujoco.h>

#include <random>
#include <string>
#include <vector>

#include "runtime/model/robot_models.h"
#include "runtime/model/sensor_spec.h"

namespace hmpc {

/// One reading of every sensor, in MuJoCo's conventions: quaternions w, x, y, z; vectors in the IMU body's
/// frame; the encoders in qpos / qvel order after the floating base (qpos[7:], qvel[6:]).
struct SensorReading {
  double time = 0;
  double imu_quat[4] = {1, 0, 0, 0};  ///< the IMU body's orientation in the world (drift-free)
  double imu_gyro[3] = {0, 0, 0};     ///< angular velocity, rad/s
  double imu_accel[3] = {0, 0, 0};    ///< proper acceleration (gravity included: +9.81 up at rest), m/s^2
  bool accel_outlier = false;         ///< a spike was added to this reading (for tests and evaluation only)
  /// The robot hangs still in its harness: the test stand's word, not a sensor's (RobotSensors::Read leaves it
  /// false; the harness sets it). The estimator takes the velocity as zero meanwhile.
  bool held = false;
  std::vector<double> joint_qpos, joint_qvel;
  std::vector<double> foot_force;     ///< the normal contact force under each SensorSpec::feet body, N
};

/// Reads the sensors of a free-floating robot from MuJoCo's data. The noise is drawn from a generator seeded
/// once, so the same seed gives the same readings; the accelerometer's bias is drawn at construction.
class RobotSensors {
 public:
  /// False from ok(), with why(), when the model lacks a body the spec names or a free joint at qpos[0:7].
  RobotSensors(const mjModel* m, const SensorSpec& spec, unsigned seed);

  bool ok() const { return ok_; }
  const std::string& why() const { return why_; }
  /// The drawn constant bias of the accelerometer, per axis.
  const double* accel_bias() const { return bias_; }

  /// Fills `out` (its vectors sized here once, then reused: no allocation after the first call). Call it after
  /// mj_step (or mj_forward): the IMU reads the pose and velocity of d's qpos and qvel and the acceleration of
  /// its qacc (the last step's), computed on a data of its own; the feet read d's contact forces. `d` is not
  /// touched, so reading the sensors leaves the simulation bit for bit as it was.
  void Read(const mjModel* m, const mjData* d, SensorReading* out);

 private:
  double Noise(double sigma) { return sigma > 0 ? sigma * normal_(rng_) : 0; }

  SensorSpec spec_;
  UniqueData scratch_;  // the IMU's kinematics, apart from the robot's data
  bool ok_ = false;
  std::string why_;
  int imu_body_ = -1;
  std::vector<int> feet_;
  double bias_[3] = {0, 0, 0};
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0, 1};
  std::uniform_real_distribution<double> uniform_{0, 1};
};

}  // namespace hmpc
