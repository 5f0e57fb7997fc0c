#include "runtime/model/state.h"

#include <algorithm>
#include <cmath>

namespace hmpc {

void State::Allocate(const mjModel* m) {
  qpos.assign(m->nq, 0.0);
  qvel.assign(m->nv, 0.0);
  act.assign(m->na, 0.0);
  mocap_pos.assign(3 * m->nmocap, 0.0);
  mocap_quat.assign(4 * m->nmocap, 0.0);
}

void State::FromData(const mjData* d) {
  time = d->time;
  std::copy(d->qpos, d->qpos + qpos.size(), qpos.begin());
  std::copy(d->qvel, d->qvel + qvel.size(), qvel.begin());
  std::copy(d->act, d->act + act.size(), act.begin());
  std::copy(d->mocap_pos, d->mocap_pos + mocap_pos.size(), mocap_pos.begin());
  std::copy(d->mocap_quat, d->mocap_quat + mocap_quat.size(), mocap_quat.begin());
}

void State::ToData(mjData* d) const {
  d->time = time;
  std::copy(qpos.begin(), qpos.end(), d->qpos);
  std::copy(qvel.begin(), qvel.end(), d->qvel);
  std::copy(act.begin(), act.end(), d->act);
  std::copy(mocap_pos.begin(), mocap_pos.end(), d->mocap_pos);
  std::copy(mocap_quat.begin(), mocap_quat.end(), d->mocap_quat);
}

bool State::IsFinite() const {
  auto finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  return std::isfinite(time) && finite(qpos) && finite(qvel) && finite(act) && finite(mocap_pos) &&
         finite(mocap_quat);
}

}  // namespace hmpc
