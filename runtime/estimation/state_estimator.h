// The robot's state from its own sensors (the seed's section II-A): the floating base from the IMU and the
// encoders, with a no-slip prior at the contacts.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <string>

#include "runtime/model/robot_models.h"
#include "runtime/model/sensor_spec.h"
#include "runtime/model/state.h"
#include "runtime/sim/robot_sensors.h"

namespace hmpc {

/// What the estimator assumes and when it complains. The sensor noise it expects comes from the robot's
/// SensorSpec; these are the estimator's own choices.
struct EstimatorOptions {
  double calibration_seconds = 0.5;   ///< still time over which the accelerometer's bias is averaged
  double still_angular_velocity = 0.1;  ///< rad/s: a gyro or encoder velocity above this while calibrating is motion
  double still_acceleration = 0.5;    ///< m/s^2: a reading this far from the calibration's running mean is motion
  double foot_force = 20;             ///< N: a measured foot carrying more than this touches the ground
  double contact_distance = 0.01;     ///< m: a foot this close to the ground touches it when its force says so
  double touch_distance = 0.003;      ///< m: another geom of the robot this close to the ground touches it
  double process_acceleration = 2;    ///< m/s^2: what the filter allows the acceleration it integrates to be off
  double contact_velocity_noise = 0.02;  ///< m/s: the no-slip prior's spread along the ground, per contact
  double contact_vertical_velocity_noise = 0.1;  ///< m/s: its spread along the ground's normal (contacts sink)
  double contact_settle = 0.01;       ///< s: a body's contacts count once it has touched the ground this long
  double height_noise = 0.003;        ///< m: a touching contact's distance to the ground as a height measurement
  /// m/s: a contact this far from the others' (or the prediction's) slips; a body two of whose contacts are
  /// this far apart turns or rolls on the ground, and all its contacts are refused.
  double slip_velocity = 0.1;
  double max_disagreement = 0.05;     ///< s: after this long the one body's contacts win over the prediction
  double max_disagreement_together = 0.3;  ///< s: the same for contacts on several bodies that agree together
  double outlier_acceleration = 1.5;  ///< m/s^2 beyond 6 sigma of the noise: a reading this far from its median is a spike
  double max_reading_gap = 0.005;     ///< s: readings further apart than this mean a stale IMU
  double max_acceleration = 300;      ///< m/s^2: a reading beyond this is out of range
  double max_angular_velocity = 50;   ///< rad/s
  double confident_velocity_std = 0.1;  ///< m/s: above this standard deviation the estimate is not confident
  /// s: the estimate is confident only this long after the contacts last confirmed the velocity the acceleration
  /// gave, all of them agreeing (a slip leaves an error the filter's spread misses).
  double max_unconfirmed = 0.1;
  double confirm_velocity = 0.05;    ///< m/s (and 3 sigma of the filter's): contacts this close to it confirm it
  double confirm_time = 0.02;        ///< s: contacts confirm the velocity once they have agreed this long
  /// s: how long the accelerometer alone is trusted to check the filter's velocity (within confirm_velocity)
  double inertial_window = 0.5;
  /// m/s (and 3 sigma of the filter's): contacts whose consensus is farther than this from the accelerometer's
  /// own integration over its longer window disagree, as they do with the prediction beyond slip_velocity
  /// (a filter that has followed feet sliding together agrees with them; the accelerometer does not).
  double inertial_gate = 0.1;
};

/// How the estimate stands: published with it.
struct EstimateStatus {
  bool calibrated = false;
  /// Calibrated, the filter's velocity spread small, no fault in the last 50 ms, and every contact confirmed the
  /// integrated velocity within the last max_unconfirmed.
  bool confident = false;
  double calibration_progress = 0;  ///< 0-1
  double position_std[3] = {0, 0, 0};  ///< m, the filter's standard deviation of the IMU point's position
  double velocity_std[3] = {0, 0, 0};  ///< m/s
  double accel_bias[3] = {0, 0, 0};    ///< the calibrated bias, IMU frame
  int contacts = 0;             ///< contacts whose no-slip prior the last update used
  long readings = 0, refused_readings = 0, outliers = 0, slips = 0, stale_gaps = 0, calibration_restarts = 0;
  long inertial_disputes = 0;   ///< updates whose velocity the accelerometer's own integration disputed
  /// The last fault (a static string; of several in one reading, the first), empty while none; `fault_time`
  /// when it happened. Every fault is counted in its own figure above.
  const char* fault = "";
  double fault_time = -1;
};

/// The seed's estimator, as a per-axis Kalman filter over the IMU point's world position and velocity: it
/// calibrates the accelerometer's bias while the robot stands still, integrates the acceleration (rotated by
/// the IMU's drift-free orientation, gravity removed), and corrects with the no-slip prior: with the encoders'
/// joint velocities, the contacts that touch the ground (MuJoCo's kinematics and collision detection on the
/// robot's model at the estimated pose, or a foot's force sensor) do not move, and their distance to the ground
/// is zero; while the harness says the robot hangs still (SensorReading::held), its velocity is zero. A contact
/// whose implied velocity disagrees with the others is refused as slipping, and so are all the contacts of a body
/// that disagree among themselves (it turns or rolls on the ground); contacts that agree together but
/// not with the prediction or the accelerometer's own integration over the last half second (feet sliding
/// together) are refused for a while. An accelerometer spike (the seed's ODE artefact: a reading far from the
/// median of the last three) is replaced by that median; every other reading is integrated as it is.
///
/// One call per sensor reading; no allocation after construction.
class StateEstimator {
 public:
  /// `m`: the robot's model (any with the robot's state layout: it is copied, its geoms' margins widened for
  /// the contact test). False from ok() with why() when the spec names a body the model lacks.
  StateEstimator(const mjModel* m, const SensorSpec& sensors, const EstimatorOptions& options);

  bool ok() const { return ok_; }
  const std::string& why() const { return why_; }

  /// Where the robot starts on the ground (a real robot's start mark): the world x, y of the root. Height and
  /// orientation come from the sensors. Before the first reading; the model's qpos0 by default.
  void SetStartMark(double x, double y);

  /// Takes one reading; returns false (and counts it, with the fault) when it is refused: not finite, out of
  /// range, sized for another robot, or not newer than the last (a held reading may repeat the last one's
  /// time: the harness's clock stands still).
  bool Update(const SensorReading& reading);

  /// The estimated state (root from the filter, joints from the encoders; act and mocap left as they are).
  void Estimate(State* state) const;
  const EstimateStatus& status() const { return status_; }

  /// A contact whose no-slip prior the last update used: the body, and the point in the body's frame.
  struct BelievedContact {
    int body = -1;
    double local[3] = {0, 0, 0};
  };
  static constexpr int kMaxContacts = 32;  ///< contacts of one update at most; more (a lying robot) are sampled
  int believed_contacts() const { return nbelieved_; }
  const BelievedContact& believed_contact(int i) const { return believed_[i]; }
  /// The robot time of the last reading taken (0 before the first).
  double time() const { return last_time_; }

 private:
  struct AxisFilter {
    double p = 0, v = 0;
    double P[2][2] = {{1e-4, 0}, {0, 1e-4}};
    void Predict(double a, double dt, double q);
    void Measure(int row, double z, double r);
  };
  void Fault(const char* what, double time);
  bool Valid(const SensorReading& r) const;
  void Calibrate(const SensorReading& r, const double* accel);
  void Kinematics(const SensorReading& r);
  void Correct(const SensorReading& r);
  void CheckInertial(double time, double dt);

  const EstimatorOptions options_;
  const SensorSpec sensors_;
  UniqueModel model_;
  UniqueData data_;
  bool ok_ = false;
  std::string why_;
  int imu_body_ = -1;
  std::array<int, 8> feet_{};
  int nfeet_ = 0;
  std::array<AxisFilter, 3> axis_;
  EstimateStatus status_;
  double last_time_ = 0, disagreeing_since_ = -1;
  double confirmed_time_ = -1;  // when contacts last agreed with the integrated velocity
  double confirming_since_ = -1;  // since when they have agreed, reading after reading (-1: they disagree)
  long confirmed_update_ = -10;   // the update in which they last agreed
  bool was_held_ = false;         // the last reading was in the harness
  // The acceleration of the last reading (world frame, gravity removed), and the velocity it alone gives since
  // each track's anchor.
  double world_acceleration_[3] = {0, 0, 0};
  double raw_world_acceleration_[3] = {0, 0, 0};  // the same with a spike left in
  struct InertialTrack {
    double v[3] = {0, 0, 0};
    double since = 0;
  };
  std::array<InertialTrack, 2> inertial_;
  bool inertial_started_ = false;
  long update_calls_ = 0, fault_update_ = -1;  // which call to Update raised the last fault
  bool started_ = false;
  double start_x_ = 0, start_y_ = 0;
  // Calibration: running sums of the bias and of the readings, over a still period.
  double calibration_start_ = 0, bias_sum_[3] = {0, 0, 0}, accel_mean_[3] = {0, 0, 0};
  long calibration_samples_ = 0;
  // The last three raw accelerometer readings, for the median.
  double recent_[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  int recent_count_ = 0;
  // From the kinematics of the last reading.
  double root_quat_[4] = {1, 0, 0, 0}, imu_offset_[3] = {0, 0, 0};  // root to IMU, world frame
  double root_angular_[3] = {0, 0, 0};   // root's angular velocity, its own frame (MuJoCo's qvel[3:6])
  double imu_relative_velocity_[3] = {0, 0, 0};  // the IMU point's velocity with the root's linear velocity zero
  // Scratch, sized at construction.
  std::vector<double> qvel_, jacp_, jacr_;
  // Per body: the update in which it last touched the ground, and since when it has touched without a break.
  std::array<BelievedContact, kMaxContacts> believed_{};
  int nbelieved_ = 0;
  std::vector<long> touched_;
  std::vector<double> touch_start_;
  long updates_ = 0;
};

}  // namespace hmpc
