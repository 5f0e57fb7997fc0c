#include "runtime/lcm/state_message.h"

#include <cmath>

#include "runtime/lcm/finite.h"

namespace hmpc {
namespace {

}  // namespace

void FillStateMessage(const mjModel* m, mjData* d, int64_t sequence, int64_t utime, lcmt_robot_state* msg) {
  msg->utime = utime;
  msg->sequence = sequence;
  msg->time = d->time;
  msg->nq = m->nq;
  msg->nv = m->nv;
  msg->na = m->na;
  msg->qpos.assign(d->qpos, d->qpos + m->nq);
  msg->qvel.assign(d->qvel, d->qvel + m->nv);
  msg->act.assign(d->act, d->act + m->na);

  int joints = 0;
  for (int i = 0; i < m->nu; i++) joints += m->actuator_trntype[i] == mjTRN_JOINT;
  msg->njoint = joints;
  msg->joint_position.resize(joints);
  msg->joint_velocity.resize(joints);
  int k = 0;
  for (int i = 0; i < m->nu; i++) {
    if (m->actuator_trntype[i] != mjTRN_JOINT) continue;
    const int j = m->actuator_trnid[2 * i];
    msg->joint_position[k] = d->qpos[m->jnt_qposadr[j]];
    msg->joint_velocity[k] = d->qvel[m->jnt_dofadr[j]];
    k++;
  }
  // The IMU sits at the root body's frame.
  const int imu = m->nbody > 1 ? 1 : 0;
  msg->quat_size = 4;
  msg->imu_orientation.assign(d->xquat + 4 * imu, d->xquat + 4 * imu + 4);
  msg->vector_size = 3;
  double motion[6];
  mj_objectVelocity(m, d, mjOBJ_BODY, imu, motion, 1);
  msg->imu_angular_velocity.assign(motion, motion + 3);
  // cacc carries gravity as an upward acceleration of the world, which is what an accelerometer reads.
  mj_rnePostConstraint(m, d);
  mj_objectAcceleration(m, d, mjOBJ_BODY, imu, motion, 1);
  msg->imu_linear_acceleration.assign(motion + 3, motion + 6);
}

bool StateFromMessage(const lcmt_robot_state& msg, const mjModel* m, State* state, std::string* why) {
  if (msg.nq != m->nq || msg.nv != m->nv || msg.na != m->na) {
    *why = "robot state for a model with nq=" + std::to_string(msg.nq) + " nv=" + std::to_string(msg.nv) +
           " na=" + std::to_string(msg.na) + ", this model has nq=" + std::to_string(m->nq) + " nv=" +
           std::to_string(m->nv) + " na=" + std::to_string(m->na);
    return false;
  }
  if (!std::isfinite(msg.time) || !AllFinite(msg.qpos) || !AllFinite(msg.qvel) || !AllFinite(msg.act)) {
    *why = "robot state has a value that is not finite (time " + std::to_string(msg.time) + ")";
    return false;
  }
  state->time = msg.time;
  std::copy(msg.qpos.begin(), msg.qpos.end(), state->qpos.begin());
  std::copy(msg.qvel.begin(), msg.qvel.end(), state->qvel.begin());
  std::copy(msg.act.begin(), msg.act.end(), state->act.begin());
  return true;
}

}  // namespace hmpc
