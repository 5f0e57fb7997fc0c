#include "runtime/lcm/state_message.h"

#include <cmath>

#include "runtime/lcm/finite.h"

namespace hmpc {

void FillStateMessage(const mjModel* m, const mjData* d, int64_t sequence, int64_t utime, lcmt_robot_state* msg) {
  msg->utime = utime;
  msg->sequence = sequence;
  msg->time = d->time;
  msg->nq = m->nq;
  msg->nv = m->nv;
  msg->na = m->na;
  msg->qpos.assign(d->qpos, d->qpos + m->nq);
  msg->qvel.assign(d->qvel, d->qvel + m->nv);
  msg->act.assign(d->act, d->act + m->na);
}

void FillStateMessage(const State& state, int64_t sequence, int64_t utime, lcmt_robot_state* msg) {
  msg->utime = utime;
  msg->sequence = sequence;
  msg->time = state.time;
  msg->nq = static_cast<int32_t>(state.qpos.size());
  msg->nv = static_cast<int32_t>(state.qvel.size());
  msg->na = static_cast<int32_t>(state.act.size());
  msg->qpos.assign(state.qpos.begin(), state.qpos.end());
  msg->qvel.assign(state.qvel.begin(), state.qvel.end());
  msg->act.assign(state.act.begin(), state.act.end());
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
