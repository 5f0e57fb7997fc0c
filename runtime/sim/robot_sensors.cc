#include "runtime/sim/robot_sensors.h"

namespace hmpc {

RobotSensors::RobotSensors(const mjModel* m, const SensorSpec& spec, unsigned seed) : spec_(spec), rng_(seed) {
  imu_body_ = mj_name2id(m, mjOBJ_BODY, spec.imu_body.c_str());
  if (imu_body_ < 0) {
    why_ = "sensors: the model has no body '" + spec.imu_body + "' for the IMU";
    return;
  }
  for (const std::string& foot : spec.feet) {
    const int id = mj_name2id(m, mjOBJ_BODY, foot.c_str());
    if (id < 0) {
      why_ = "sensors: the model has no foot body '" + foot + "'";
      return;
    }
    feet_.push_back(id);
  }
  if (m->njnt < 1 || m->jnt_type[0] != mjJNT_FREE || m->jnt_qposadr[0] != 0) {
    why_ = "sensors: the robot has no floating base (a free joint first)";
    return;
  }
  for (double& b : bias_) b = Noise(spec.accel_bias);
  ok_ = true;
}

void RobotSensors::Read(const mjModel* m, mjData* d, SensorReading* out) {
  out->time = d->time;
  // After mj_step, qpos and qvel are the new state but the poses and velocities mj_forward derived are the
  // step's start: bring those to the new state. The acceleration (cacc, from qacc) stays the step's own, the
  // acceleration that took the velocity to this one, as an accelerometer averages over its sample.
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_comVel(m, d);
  mj_rnePostConstraint(m, d);
  for (int i = 0; i < 4; i++) out->imu_quat[i] = d->xquat[4 * imu_body_ + i];
  // The body frame (XBODY), where xquat is, not the inertial frame (mjOBJ_BODY), which turns with the mass.
  double velocity[6], acceleration[6];  // [angular; linear], in the body's frame
  mj_objectVelocity(m, d, mjOBJ_XBODY, imu_body_, velocity, 1);
  mj_objectAcceleration(m, d, mjOBJ_XBODY, imu_body_, acceleration, 1);
  for (int i = 0; i < 3; i++) {
    out->imu_gyro[i] = velocity[i] + Noise(spec_.gyro_noise);
    out->imu_accel[i] = acceleration[3 + i] + bias_[i] + Noise(spec_.accel_noise);
  }
  out->accel_outlier = spec_.outlier_probability > 0 && uniform_(rng_) < spec_.outlier_probability;
  if (out->accel_outlier) {
    const int axis = static_cast<int>(uniform_(rng_) * 3) % 3;
    out->imu_accel[axis] += uniform_(rng_) < 0.5 ? -spec_.outlier_magnitude : spec_.outlier_magnitude;
  }
  const int joints_q = m->nq - 7, joints_v = m->nv - 6;
  out->joint_qpos.resize(joints_q);
  out->joint_qvel.resize(joints_v);
  for (int i = 0; i < joints_q; i++) out->joint_qpos[i] = d->qpos[7 + i] + Noise(spec_.encoder_position_noise);
  for (int i = 0; i < joints_v; i++) out->joint_qvel[i] = d->qvel[6 + i] + Noise(spec_.encoder_velocity_noise);
  out->foot_force.assign(feet_.size(), 0.0);
  for (int c = 0; c < d->ncon; c++) {
    const mjContact& contact = d->contact[c];
    const int b1 = m->geom_bodyid[contact.geom1], b2 = m->geom_bodyid[contact.geom2];
    for (size_t f = 0; f < feet_.size(); f++) {
      if (b1 != feet_[f] && b2 != feet_[f]) continue;
      double force[6];
      mj_contactForce(m, d, c, force);
      out->foot_force[f] += force[0];  // the normal component, in the contact frame
    }
  }
}

}  // namespace hmpc
