#include "runtime/estimation/state_estimator.h"

#include <algorithm>
#include <cmath>

#include "runtime/model/ground_height.h"

namespace hmpc {
namespace {

bool Finite(const double* v, int n) {
  for (int i = 0; i < n; i++) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

bool Finite(const std::vector<double>& v) { return Finite(v.data(), static_cast<int>(v.size())); }

double Median3(double a, double b, double c) { return std::max(std::min(a, b), std::min(std::max(a, b), c)); }

double Norm3(const double* v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

}  // namespace

// Constant acceleration over dt with white acceleration noise of spread q: x = [p, v].
void StateEstimator::AxisFilter::Predict(double a, double dt, double q) {
  p += v * dt + 0.5 * a * dt * dt;
  v += a * dt;
  // P = F P F' + Q, F = [1 dt; 0 1], Q = q^2 [dt^4/4 dt^3/2; dt^3/2 dt^2].
  const double p00 = P[0][0] + dt * (P[1][0] + P[0][1]) + dt * dt * P[1][1];
  const double p01 = P[0][1] + dt * P[1][1];
  const double p11 = P[1][1];
  const double q2 = q * q;
  P[0][0] = p00 + q2 * dt * dt * dt * dt / 4;
  P[0][1] = P[1][0] = p01 + q2 * dt * dt * dt / 2;
  P[1][1] = p11 + q2 * dt * dt;
}

// A scalar measurement z of the state's entry `row` (0 the position, 1 the velocity), with variance r: the
// Kalman update, P kept symmetric.
void StateEstimator::AxisFilter::Measure(int row, double z, double r) {
  const double s = P[row][row] + r;
  const double k0 = P[0][row] / s, k1 = P[1][row] / s;
  const double innovation = z - (row == 0 ? p : v);
  p += k0 * innovation;
  v += k1 * innovation;
  const double p00 = P[0][0] - k0 * P[row][0], p01 = P[0][1] - k0 * P[row][1], p11 = P[1][1] - k1 * P[row][1];
  P[0][0] = p00;
  P[0][1] = P[1][0] = p01;
  P[1][1] = p11;
}

StateEstimator::StateEstimator(const mjModel* m, const SensorSpec& sensors, const EstimatorOptions& options)
    : options_(options), sensors_(sensors), model_(CopyModel(m)) {
  if (!model_) {
    why_ = "estimator: could not copy the robot's model";
    return;
  }
  mjModel* own = model_.get();
  // The contact test: collision detection reports every geom pair closer than its margin.
  for (int g = 0; g < own->ngeom; g++) own->geom_margin[g] = std::max(own->geom_margin[g], options.contact_distance);
  own->opt.disableflags &= ~(mjDSBL_CONTACT | mjDSBL_CONSTRAINT);
  data_.reset(mj_makeData(own));
  if (own->njnt < 1 || own->jnt_type[0] != mjJNT_FREE || own->jnt_qposadr[0] != 0) {
    why_ = "estimator: the robot has no floating base (a free joint first)";
    return;
  }
  imu_body_ = mj_name2id(own, mjOBJ_BODY, sensors.imu_body.c_str());
  if (imu_body_ < 0) {
    why_ = "estimator: the model has no body '" + sensors.imu_body + "' for the IMU";
    return;
  }
  for (const std::string& foot : sensors.feet) {
    const int id = mj_name2id(own, mjOBJ_BODY, foot.c_str());
    if (id < 0 || nfeet_ >= static_cast<int>(feet_.size())) {
      why_ = id < 0 ? "estimator: the model has no foot body '" + foot + "'" : "estimator: more than 8 feet";
      return;
    }
    feet_[nfeet_++] = id;
  }
  start_x_ = own->qpos0[0];
  start_y_ = own->qpos0[1];
  qvel_.assign(own->nv, 0.0);
  touched_.assign(own->nbody, -10);
  touch_start_.assign(own->nbody, 0.0);
  jacp_.assign(3 * own->nv, 0.0);
  jacr_.assign(3 * own->nv, 0.0);
  ok_ = true;
}

void StateEstimator::SetStartMark(double x, double y) {
  start_x_ = x;
  start_y_ = y;
}

void StateEstimator::Fault(const char* what, double time) {
  if (fault_update_ == update_calls_) return;  // a reading's first fault is its news
  fault_update_ = update_calls_;
  status_.fault = what;
  status_.fault_time = time;
}

bool StateEstimator::Valid(const SensorReading& r) const {
  const mjModel* m = model_.get();
  if (static_cast<int>(r.joint_qpos.size()) != m->nq - 7 || static_cast<int>(r.joint_qvel.size()) != m->nv - 6 ||
      static_cast<int>(r.foot_force.size()) != nfeet_) {
    return false;
  }
  if (!std::isfinite(r.time) || !Finite(r.imu_quat, 4) || !Finite(r.imu_gyro, 3) || !Finite(r.imu_accel, 3) ||
      !Finite(r.joint_qpos) || !Finite(r.joint_qvel) || !Finite(r.foot_force)) {
    return false;
  }
  const double quat_norm = std::sqrt(r.imu_quat[0] * r.imu_quat[0] + r.imu_quat[1] * r.imu_quat[1] +
                                     r.imu_quat[2] * r.imu_quat[2] + r.imu_quat[3] * r.imu_quat[3]);
  for (int i = 0; i < 3; i++) {
    if (std::fabs(r.imu_accel[i]) > options_.max_acceleration) return false;
    if (std::fabs(r.imu_gyro[i]) > options_.max_angular_velocity) return false;
  }
  return std::fabs(quat_norm - 1) < 0.01;
}

bool StateEstimator::Update(const SensorReading& r) {
  if (!ok_) return false;
  update_calls_++;
  if (!Valid(r)) {
    status_.refused_readings++;
    Fault("refused a reading: not finite, out of range, or sized for another robot", started_ ? last_time_ : 0);
    status_.confident = false;
    return false;
  }
  // A held reading may repeat the last one's time: the harness stops the robot's clock while it waits.
  const bool repeated_while_held = started_ && r.held && r.time == last_time_;
  if (started_ && r.time <= last_time_ && !repeated_while_held) {
    status_.refused_readings++;
    Fault("refused a reading: not newer than the last (a stale IMU)", last_time_);
    status_.confident = false;
    return false;
  }
  const double dt = started_ ? r.time - last_time_ : 0;
  if (dt > options_.max_reading_gap) {
    status_.stale_gaps++;
    Fault("IMU stale: a gap between readings longer than max_reading_gap (integrated across it)", r.time);
  }
  status_.readings++;

  // A spike (the seed's ODE artefact) is a reading far from the median of the last three; only a spike is
  // replaced by that median. Taking the median of every reading would also take away the impacts of a foot
  // that chatters on the ground (a few readings each), and the filter would integrate a velocity change the
  // robot never had (2 m/s^2 for 0.1 s at reach-far's last step).
  for (int i = 0; i < 3; i++) {
    recent_[0][i] = recent_[1][i];
    recent_[1][i] = recent_[2][i];
    recent_[2][i] = r.imu_accel[i];
  }
  recent_count_ = std::min(recent_count_ + 1, 3);
  double accel[3], median[3];
  bool spike = false;
  for (int i = 0; i < 3; i++) {
    median[i] = recent_count_ < 3 ? r.imu_accel[i] : Median3(recent_[0][i], recent_[1][i], recent_[2][i]);
    spike = spike || std::fabs(r.imu_accel[i] - median[i]) > options_.outlier_acceleration + 6 * sensors_.accel_noise;
  }
  for (int i = 0; i < 3; i++) accel[i] = spike ? median[i] : r.imu_accel[i];
  if (spike) status_.outliers++;

  const mjModel* m = model_.get();
  // Proper acceleration to world acceleration: rotate by the IMU's orientation, add gravity back.
  double imu_mat[9];
  mju_quat2Mat(imu_mat, r.imu_quat);
  if (!started_) {
    started_ = true;
    calibration_start_ = r.time;
    last_time_ = r.time;
    // The root at the start mark, lowered until the robot's lowest point touches the ground it starts on.
    for (int i = 0; i < 3; i++) axis_[i].p = 0;
    Kinematics(r);
    const double lowest = LowestGeomHeight(m, data_.get());
    const double root[3] = {start_x_, start_y_, data_->qpos[2] - (std::isfinite(lowest) ? lowest : 0)};
    for (int i = 0; i < 3; i++) {
      axis_[i].p = root[i] + imu_offset_[i];
      axis_[i].v = 0;
      axis_[i].P[0][0] = i == 2 ? 0.01 * 0.01 : 1e-6;
      axis_[i].P[1][1] = 0.05 * 0.05;
      axis_[i].P[0][1] = axis_[i].P[1][0] = 0;
    }
  }
  last_time_ = r.time;

  if (!status_.calibrated) {
    Calibrate(r, accel);
    for (AxisFilter& f : axis_) f.Predict(0, dt, options_.process_acceleration);
  } else {
    double proper[3], world[3];
    for (int i = 0; i < 3; i++) proper[i] = accel[i] - status_.accel_bias[i];
    mju_mulMatVec(world, imu_mat, proper, 3, 3);
    for (int i = 0; i < 3; i++) {
      world_acceleration_[i] = world[i] + m->opt.gravity[i];
      axis_[i].Predict(world_acceleration_[i], dt, options_.process_acceleration);
    }
    // The raw reading too, spikes and all, for the inertial check: a foot's impact may be as large and as
    // short as a spike, and a spike of one reading adds only its magnitude times dt.
    for (int i = 0; i < 3; i++) proper[i] = r.imu_accel[i] - status_.accel_bias[i];
    mju_mulMatVec(world, imu_mat, proper, 3, 3);
    for (int i = 0; i < 3; i++) raw_world_acceleration_[i] = world[i] + m->opt.gravity[i];
  }
  if (was_held_ && !r.held) {
    // Let go: the harness's word ends, and the robot may leave it moving in a way no sensor saw (a real
    // harness's release jolts it). Only the contacts confirm the velocity from here.
    confirming_since_ = -1;
    confirmed_time_ = -1;
    confirmed_update_ = -10;
  }
  was_held_ = r.held;
  Kinematics(r);
  Correct(r);
  if (status_.calibrated) CheckInertial(r.time, dt);
  if (!status_.calibrated && status_.fault_time != r.time) {
    // Still: the velocity is zero (the no-slip prior says as much where the robot touches the ground).
    for (AxisFilter& f : axis_) f.Measure(1, 0, 1e-6);
  } else if (r.held) {
    // Calibrated and still in the harness, which may hold the robot clear of the ground for as long as the
    // planner warms up (seconds): without this the filter would integrate the accelerometer's noise all that
    // while. The harness's word confirms the velocity as contacts would.
    for (AxisFilter& f : axis_) f.Measure(1, 0, 1e-6);
    if (confirmed_update_ != updates_ - 1 && confirmed_update_ != updates_) confirming_since_ = r.time;
    confirmed_time_ = r.time;
    confirmed_update_ = updates_;
  }

  // The root's state from the filter's point.
  for (int i = 0; i < 3; i++) {
    data_->qpos[i] = axis_[i].p - imu_offset_[i];
    data_->qvel[i] = axis_[i].v - imu_relative_velocity_[i];
    status_.position_std[i] = std::sqrt(std::max(0.0, axis_[i].P[0][0]));
    status_.velocity_std[i] = std::sqrt(std::max(0.0, axis_[i].P[1][1]));
  }
  const double worst_velocity_std = std::max({status_.velocity_std[0], status_.velocity_std[1], status_.velocity_std[2]});
  status_.confident = status_.calibrated && worst_velocity_std < options_.confident_velocity_std &&
                      (status_.fault_time < 0 || r.time - status_.fault_time > 0.05) &&
                      confirming_since_ >= 0 && confirmed_time_ - confirming_since_ >= options_.confirm_time &&
                      r.time - confirmed_time_ <= options_.max_unconfirmed;
  return true;
}

void StateEstimator::Calibrate(const SensorReading& r, const double* accel) {
  const mjModel* m = model_.get();
  // What a still accelerometer reads: gravity's reaction, in the IMU's frame.
  double up_world[3], up_imu[3], conj[4];
  for (int i = 0; i < 3; i++) up_world[i] = -m->opt.gravity[i];
  mju_negQuat(conj, r.imu_quat);
  mju_rotVecQuat(up_imu, up_world, conj);
  bool moving = Norm3(r.imu_gyro) > options_.still_angular_velocity;
  for (double qdot : r.joint_qvel) moving = moving || std::fabs(qdot) > options_.still_angular_velocity;
  if (calibration_samples_ >= 20) {
    for (int i = 0; i < 3; i++) moving = moving || std::fabs(accel[i] - accel_mean_[i]) > options_.still_acceleration;
  }
  if (moving) {
    status_.calibration_restarts++;
    Fault("moved while calibrating (a push?): the bias calibration starts again", r.time);
    calibration_start_ = r.time;
    calibration_samples_ = 0;
    for (int i = 0; i < 3; i++) bias_sum_[i] = accel_mean_[i] = 0;
    status_.calibration_progress = 0;
    return;
  }
  calibration_samples_++;
  for (int i = 0; i < 3; i++) {
    bias_sum_[i] += accel[i] - up_imu[i];
    accel_mean_[i] += (accel[i] - accel_mean_[i]) / calibration_samples_;
  }
  const double elapsed = r.time - calibration_start_;
  status_.calibration_progress = std::min(1.0, elapsed / options_.calibration_seconds);
  if (elapsed >= options_.calibration_seconds && calibration_samples_ > 0) {
    for (int i = 0; i < 3; i++) status_.accel_bias[i] = bias_sum_[i] / calibration_samples_;
    status_.calibrated = true;
  }
}

void StateEstimator::Kinematics(const SensorReading& r) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  // The root at the origin: where the IMU sits from the root, and how it is turned, from the encoders.
  for (int i = 0; i < 3; i++) d->qpos[i] = 0;
  d->qpos[3] = 1;
  d->qpos[4] = d->qpos[5] = d->qpos[6] = 0;
  std::copy(r.joint_qpos.begin(), r.joint_qpos.end(), d->qpos + 7);
  mj_kinematics(m, d);
  double relative[4], conj[4], offset_local[3];
  mju_copy(relative, d->xquat + 4 * imu_body_, 4);
  mju_copy(offset_local, d->xpos + 3 * imu_body_, 3);
  mju_negQuat(conj, relative);
  mju_mulQuat(root_quat_, r.imu_quat, conj);
  mju_normalize4(root_quat_);
  mju_rotVecQuat(imu_offset_, offset_local, root_quat_);

  // The robot where the filter has it.
  for (int i = 0; i < 3; i++) d->qpos[i] = axis_[i].p - imu_offset_[i];
  mju_copy(d->qpos + 3, root_quat_, 4);
  mj_kinematics(m, d);
  mj_comPos(m, d);

  // The root's angular velocity: the gyro's, less what the joints between root and IMU add.
  mj_jacBody(m, d, jacp_.data(), jacr_.data(), imu_body_);
  double joint_angular[3] = {0, 0, 0}, imu_world[3], root_world[3], root_conj[4];
  for (int k = 0; k < 3; k++) {
    for (int j = 6; j < m->nv; j++) joint_angular[k] += jacr_[k * m->nv + j] * r.joint_qvel[j - 6];
  }
  mju_mulMatVec(imu_world, d->xmat + 9 * imu_body_, r.imu_gyro, 3, 3);
  for (int k = 0; k < 3; k++) root_world[k] = imu_world[k] - joint_angular[k];
  mju_negQuat(root_conj, root_quat_);
  mju_rotVecQuat(root_angular_, root_world, root_conj);

  // Velocities with the root's linear velocity zero: the IMU point's is what the joints and the turn give.
  qvel_[0] = qvel_[1] = qvel_[2] = 0;
  for (int k = 0; k < 3; k++) qvel_[3 + k] = root_angular_[k];
  std::copy(r.joint_qvel.begin(), r.joint_qvel.end(), qvel_.begin() + 6);
  std::copy(qvel_.begin(), qvel_.end(), d->qvel);
  for (int k = 0; k < 3; k++) {
    imu_relative_velocity_[k] = 0;
    for (int j = 3; j < m->nv; j++) imu_relative_velocity_[k] += jacp_[k * m->nv + j] * qvel_[j];
  }
}

void StateEstimator::Correct(const SensorReading& r) {
  const double time = r.time;
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  mj_collision(m, d);
  updates_++;
  double implied[kMaxContacts][3], distance[kMaxContacts], point[kMaxContacts][3];
  int contact_body[kMaxContacts];
  int n = 0;
  const int stride = std::max(1, d->ncon / kMaxContacts + (d->ncon % kMaxContacts != 0));
  for (int c = 0; c < d->ncon && n < kMaxContacts; c += stride) {
    const mjContact& contact = d->contact[c];
    const int b1 = m->geom_bodyid[contact.geom1], b2 = m->geom_bodyid[contact.geom2];
    if ((b1 == 0) == (b2 == 0)) continue;  // only the robot against the world
    const int body = b1 == 0 ? b2 : b1;
    if (m->body_rootid[body] != m->body_rootid[imu_body_]) continue;  // a target, not the robot
    if (contact.dist > options_.contact_distance) continue;
    // A foot with a force sensor touches when it carries weight; others when collision detection says so.
    bool measured = false, loaded = true;
    for (int f = 0; f < nfeet_; f++) {
      if (feet_[f] == body) {
        measured = true;
        loaded = r.foot_force[f] > options_.foot_force;
      }
    }
    if (measured && !loaded) continue;
    // Without a force sensor only nearness tells: a body a centimetre above the ground is moving over it.
    if (!measured && contact.dist > options_.touch_distance) continue;
    // A body that has just struck the ground is not yet still: its contacts count once it has touched for
    // contact_settle.
    if (touched_[body] != updates_ - 1 && touched_[body] != updates_) touch_start_[body] = time;
    touched_[body] = updates_;
    if (time - touch_start_[body] < options_.contact_settle - 1e-9) continue;
    mj_jac(m, d, jacp_.data(), nullptr, contact.pos, body);
    for (int k = 0; k < 3; k++) {
      double v = 0;
      for (int j = 3; j < m->nv; j++) v += jacp_[k * m->nv + j] * qvel_[j];
      implied[n][k] = imu_relative_velocity_[k] - v;  // the IMU point's velocity if this point stands still
    }
    distance[n] = contact.dist;
    mju_copy3(point[n], contact.pos);
    contact_body[n] = body;
    n++;
  }
  // Slipping: a contact whose implied velocity is far from the median of all is refused. Contacts on two
  // bodies or more that agree are believed; those of one body alone must also agree with the prediction,
  // unless they have disagreed for max_disagreement (then the integration, not the contact, is wrong).
  bool keep[kMaxContacts];
  int kept = 0;
  double median[3];
  for (int k = 0; k < 3; k++) {
    double values[kMaxContacts];
    for (int i = 0; i < n; i++) values[i] = implied[i][k];
    std::nth_element(values, values + n / 2, values + n);
    median[k] = n > 0 ? values[n / 2] : 0;
  }
  int first_body = -1;
  bool several_bodies = false;
  for (int i = 0; i < n; i++) {
    double gap[3];
    for (int k = 0; k < 3; k++) gap[k] = implied[i][k] - median[k];
    keep[i] = Norm3(gap) <= options_.slip_velocity;
    // A body whose own contacts disagree turns or rolls on the ground (a toe-off, a pivot): none of its
    // points is still, and the median may fall on either side of it, so none of its contacts is believed.
    for (int j = 0; j < n && keep[i]; j++) {
      if (contact_body[j] != contact_body[i]) continue;
      for (int k = 0; k < 3; k++) gap[k] = implied[i][k] - implied[j][k];
      keep[i] = Norm3(gap) <= options_.slip_velocity;
    }
    if (!keep[i]) continue;
    kept++;
    if (first_body < 0) first_body = contact_body[i];
    several_bodies = several_bodies || contact_body[i] != first_body;
  }
  bool refused = kept < n;
  // The consensus against the velocity the acceleration gave: when every contact agrees with it, it confirms
  // the estimate.
  double gap[3], spread = 0;
  for (int k = 0; k < 3; k++) {
    gap[k] = median[k] - axis_[k].v;
    spread = std::max(spread, std::sqrt(std::max(0.0, axis_[k].P[1][1])));
  }
  bool agrees = Norm3(gap) <= options_.slip_velocity + 3 * spread;
  // And against the accelerometer's own integration over the longer of its two windows: a filter that has
  // followed feet sliding together agrees with them, the accelerometer does not.
  if (inertial_started_) {
    const InertialTrack& older = inertial_[0].since <= inertial_[1].since ? inertial_[0] : inertial_[1];
    double inertial_gap[3];
    for (int k = 0; k < 3; k++) inertial_gap[k] = median[k] - older.v[k];
    agrees = agrees && Norm3(inertial_gap) <= options_.inertial_gate + 3 * spread;
  }
  // Two contacts or more pin a body's motion where one point may roll or slide unseen; a confirmation counts
  // once it has held for confirm_time (a moment's agreement with a wrong prediction is chance).
  if (kept >= 2 && kept == n && Norm3(gap) <= options_.confirm_velocity + 3 * spread) {
    if (confirmed_update_ != updates_ - 1) confirming_since_ = time;  // the agreement begins with this reading
    confirmed_time_ = time;
    confirmed_update_ = updates_;
  } else if (n > 0) {
    confirming_since_ = -1;
  }
  // Contacts that disagree with the velocity the acceleration gives are refused for a while: one body's for
  // max_disagreement, several bodies' (feet sliding together: a jolt, a fall) for max_disagreement_together;
  // past that the integration, not the contacts, is taken to be wrong.
  if (kept > 0 && status_.calibrated && !agrees) {
    if (disagreeing_since_ < 0) disagreeing_since_ = time;
    const double bound = several_bodies ? options_.max_disagreement_together : options_.max_disagreement;
    if (time - disagreeing_since_ < bound) {
      refused = true;
      kept = 0;
      if (several_bodies) {
        Fault("the contacts agree with each other but not with the integrated acceleration (slipping together?)", time);
      }
    } else {
      Fault("the contacts and the integrated acceleration disagree: the estimate follows the contacts", time);
    }
  } else {
    disagreeing_since_ = -1;
  }
  if (refused) {
    status_.slips++;
    Fault("a contact slips: its no-slip prior is refused", time);
  }
  status_.contacts = kept;
  nbelieved_ = 0;
  if (kept == 0) return;
  for (int i = 0; i < n; i++) {
    if (!keep[i]) continue;
    BelievedContact& b = believed_[nbelieved_++];
    b.body = contact_body[i];
    double offset[3];
    mju_sub3(offset, point[i], d->xpos + 3 * b.body);
    mju_mulMatTVec(b.local, d->xmat + 9 * b.body, offset, 3, 3);
  }
  double mean[3] = {0, 0, 0}, mean_distance = 0;
  for (int i = 0; i < n; i++) {
    if (!keep[i]) continue;
    for (int k = 0; k < 3; k++) mean[k] += implied[i][k] / kept;
    mean_distance += distance[i] / kept;
  }
  const double r_velocity = options_.contact_velocity_noise * options_.contact_velocity_noise / kept;
  // The ground is z = 0: along its normal the contacts sink and bounce, so the prior is looser there.
  const double vertical = options_.contact_vertical_velocity_noise;
  for (int k = 0; k < 3; k++) axis_[k].Measure(1, mean[k], k == 2 ? vertical * vertical / kept : r_velocity);
  axis_[2].Measure(0, axis_[2].p - mean_distance, options_.height_noise * options_.height_noise);
}

// Over a fraction of a second the accelerometer alone knows the velocity's change well (its calibrated bias
// and noise add millimetres per second): a filter velocity that the contacts pull away from it follows a foot
// that slides smoothly, which no contact check sees when that foot carries the robot alone. Two tracks of the
// integrated acceleration, anchored to the filter half a window apart, each re-anchored once a window old: a
// slide is disputed for half a window at least (a velocity kept wrong longer is taken up).
void StateEstimator::CheckInertial(double time, double dt) {
  const double window = options_.inertial_window;
  if (!inertial_started_) {
    inertial_started_ = true;
    for (int t = 0; t < 2; t++) {
      for (int k = 0; k < 3; k++) inertial_[t].v[k] = axis_[k].v;
      inertial_[t].since = time - t * window / 2;
    }
    return;
  }
  bool disputed = false;
  for (InertialTrack& track : inertial_) {
    double gap[3];
    for (int k = 0; k < 3; k++) {
      track.v[k] += raw_world_acceleration_[k] * dt;
      gap[k] = axis_[k].v - track.v[k];
    }
    disputed = disputed || Norm3(gap) > options_.confirm_velocity;
  }
  if (disputed) {
    status_.inertial_disputes++;
    Fault("the contacts pull the velocity away from the accelerometer's (a foot sliding smoothly?)", time);
  }
  for (InertialTrack& track : inertial_) {
    if (time - track.since < window) continue;
    for (int k = 0; k < 3; k++) track.v[k] = axis_[k].v;
    track.since = time;
  }
}

void StateEstimator::Estimate(State* state) const {
  const mjModel* m = model_.get();
  state->time = last_time_;
  std::copy(data_->qpos, data_->qpos + m->nq, state->qpos.begin());
  std::copy(data_->qvel, data_->qvel + m->nv, state->qvel.begin());
}

}  // namespace hmpc
