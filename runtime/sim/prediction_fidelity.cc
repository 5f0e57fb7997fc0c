#include "runtime/sim/prediction_fidelity.h"

#include <algorithm>
#include <cmath>

#include "runtime/model/planning_dynamics.h"
#include "runtime/model/robot_models.h"
#include "runtime/util/statistics.h"

namespace hmpc {
namespace {

double Distance(const double* a, const double* b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

}  // namespace

void RecordedRun::Append(const mjModel* m, const mjData* d) {
  if (time.empty()) {
    nq = m->nq;
    nv = m->nv;
    nu = m->nu;
    timestep = m->opt.timestep;
  }
  time.push_back(d->time);
  qpos.insert(qpos.end(), d->qpos, d->qpos + m->nq);
  qvel.insert(qvel.end(), d->qvel, d->qvel + m->nv);
  ctrl.insert(ctrl.end(), d->ctrl, d->ctrl + m->nu);
  bool force = false;
  for (int i = 0; i < 6 * m->nbody && !force; i++) force = d->xfrc_applied[i] != 0;
  pushed.push_back(force);
}

bool MeasurePredictionFidelity(const mjModel* planning, const mjModel* simulation, const RecordedRun& run,
                               const FidelityOptions& options, FidelityResult* result, std::string* error) {
  *result = FidelityResult();
  if (options.horizons.empty() || !(options.step > 0) || !(options.every > 0)) {
    *error = "prediction fidelity needs at least one horizon and positive step and window spacing";
    return false;
  }
  if (planning->nq != run.nq || planning->nv != run.nv || planning->nu != run.nu) {
    *error = "the planning model's sizes differ from the recorded run's";
    return false;
  }
  std::vector<int> plan_bodies, sim_bodies;
  for (const std::string& name : options.bodies) {
    plan_bodies.push_back(mj_name2id(planning, mjOBJ_BODY, name.c_str()));
    sim_bodies.push_back(mj_name2id(simulation, mjOBJ_BODY, name.c_str()));
    if (plan_bodies.back() < 0 || sim_bodies.back() < 0) {
      *error = "the model has no body '" + name + "'";
      return false;
    }
  }
  const double longest = *std::max_element(options.horizons.begin(), options.horizons.end());
  const int horizon_rows = static_cast<int>(std::lround(longest / run.timestep));
  UniqueModel m = CopyModel(planning);
  m->opt.timestep = options.step;
  UniqueData d(mj_makeData(m.get()));
  UniqueData reference(mj_makeData(simulation));
  const size_t H = options.horizons.size();
  std::vector<std::vector<double>> torso(H), feet(H);
  for (double start = options.first;; start += options.every) {
    const int row = static_cast<int>(std::lround(start / run.timestep));
    if (row + horizon_rows + 1 >= run.rows()) break;
    if (std::any_of(run.pushed.begin() + row, run.pushed.begin() + row + horizon_rows + 2, [](char p) { return p; })) {
      continue;
    }
    mj_resetData(m.get(), d.get());
    mju_copy(d->qpos, run.qpos.data() + static_cast<size_t>(row) * run.nq, run.nq);
    mju_copy(d->qvel, run.qvel.data() + static_cast<size_t>(row) * run.nv, run.nv);
    d->time = 0;
    size_t next = 0;
    const int steps = static_cast<int>(std::lround(longest / options.step));
    for (int k = 0; k < steps && next < H; k++) {
      // The control the robot applied at the start of this step, held over it (a row holds the state after its
      // step and the control of that step, so the control from row r's state on is row r + 1's).
      const int at = row + 1 + std::min(horizon_rows, static_cast<int>(std::lround(k * options.step / run.timestep)));
      mju_copy(d->ctrl, run.ctrl.data() + static_cast<size_t>(at) * run.nu, run.nu);
      PlanningStep(m.get(), d.get());
      while (next < H && d->time >= options.horizons[next] - 1e-9) {
        const int then = row + static_cast<int>(std::lround(options.horizons[next] / run.timestep));
        mju_copy(reference->qpos, run.qpos.data() + static_cast<size_t>(then) * run.nq, run.nq);
        mj_kinematics(simulation, reference.get());
        mj_kinematics(m.get(), d.get());
        double worst_foot = 0;
        for (size_t b = 0; b < plan_bodies.size(); b++) {
          const double e = Distance(d->xpos + 3 * plan_bodies[b], reference->xpos + 3 * sim_bodies[b]);
          if (b == 0) {
            torso[next].push_back(e);
          } else {
            worst_foot = std::max(worst_foot, e);
          }
        }
        feet[next].push_back(worst_foot);
        next++;
      }
    }
    result->windows++;
  }
  if (result->windows == 0) {
    *error = "the run is too short (or too often pushed) for one prediction window";
    return false;
  }
  result->horizons = options.horizons;
  for (size_t h = 0; h < H; h++) {
    result->torso_median.push_back(Median(torso[h]));
    result->torso_max.push_back(*std::max_element(torso[h].begin(), torso[h].end()));
    result->feet_median.push_back(Median(feet[h]));
    result->feet_max.push_back(*std::max_element(feet[h].begin(), feet[h].end()));
  }
  return true;
}

}  // namespace hmpc
