#include "runtime/sim/robot_sensors.h"

namespace hmpc {

RobotSensors::RobotSensors(const mjModel* m, const SensorSpec& spec, unsigned seed)
    : spec_(spec), scratch_(mj_makeData(m)), rng_(seed) {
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

void RobotSensors::Read(const mjModel* m, const mjData* d, SensorReading* out) {
  out->time = d->time;
  out->held = false;
  // The poses, velocities and accelerations at d's state, computed on a data of the sensors' own: the
  // robot's data stays untouched (MuJoCo's next step depends on the last bits of what it holds).
  mjData* s = scratch_.get();
  mju_copy(s->qpos, d->qpos, m->nq);
  mju_copy(s->qvel, d->qvel, m->nv);
  mju_copy(s->qacc, d->qacc, m->nv);  // the last step's: the acceleration that took the velocity to this one
  if (m->na > 0) mju_copy(s->act, d->act, m->na);
  if (m->nmocap > 0) {
    mju_copy(s->mocap_pos, d->mocap_pos, 3 * m->nmocap);
    mju_copy(s->mocap_quat, d->mocap_quat, 4 * m->nmocap);
  }
  mj_kinematics(m, s);
  mj_comPos(m, s);
  mj_comVel(m, s);
  mj_rnePostConstraint(m, s);  // cacc from qacc (the scratch has no contacts: its forces are not used)
  for (int i = 0; i < 4; i++) out->imu_quat[i] = s->xquat[4 * imu_body_ + i];
  // The body frame (XBODY), where xquat is, not the inertial frame (mjOBJ_BODY), which turns with the mass.
  double velocity[6], acceleration[6];  // [angular; linear], in the body's frame
  mj_objectVelocity(m, s, mjOBJ_XBODY, imu_body_, velocity, 1);
  mj_objectAcceleration(m, s, mjOBJ_XBODY, imu_body_, acceleration, 1);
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
