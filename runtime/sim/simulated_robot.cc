#include "runtime/sim/simulated_robot.h"

#include <cmath>
#include <random>

#include "runtime/model/ground_height.h"

namespace hmpc {

SimulatedRobot::SimulatedRobot(UniqueModel model, const std::string& push_body)
    : model_(std::move(model)), data_(mj_makeData(model_.get())) {
  push_body_ = mj_name2id(model_.get(), mjOBJ_BODY, push_body.c_str());
  if (push_body_ < 0) push_body_ = model_->nbody > 1 ? 1 : 0;
}

void SimulatedRobot::ResetStanding(unsigned seed, double joint_noise, double velocity_noise) {
  mj_resetData(model_.get(), data_.get());
  Perturb(seed, joint_noise, velocity_noise);
  LowerToGround();
}

void SimulatedRobot::ResetLying(unsigned seed, bool on_back) {
  mjModel* m = model_.get();
  mjData* d = data_.get();
  mj_resetData(m, d);
  Perturb(seed, 0.05, 0.1);
  if (m->njnt > 0 && m->jnt_type[0] == mjJNT_FREE) {
    // A quarter turn about the world y axis: -90 degrees puts the body's forward axis up (on the back).
    const double angle = on_back ? -M_PI / 2 : M_PI / 2;
    double* q = d->qpos + m->jnt_qposadr[0] + 3;
    q[0] = std::cos(angle / 2);
    q[1] = 0;
    q[2] = std::sin(angle / 2);
    q[3] = 0;
    for (int k = 0; k < 6 && k < m->nv; k++) d->qvel[k] = 0;
  }
  LowerToGround();
}

void SimulatedRobot::Perturb(unsigned seed, double joint_noise, double velocity_noise) {
  mjModel* m = model_.get();
  mjData* d = data_.get();
  if (seed != 0) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(-1, 1);
    for (int j = 0; j < m->njnt; j++) {
      if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) continue;
      double& q = d->qpos[m->jnt_qposadr[j]];
      q += joint_noise * unit(rng);
      if (m->jnt_limited[j]) q = std::min(std::max(q, m->jnt_range[2 * j]), m->jnt_range[2 * j + 1]);
    }
    for (int k = 0; k < 6 && k < m->nv; k++) d->qvel[k] = velocity_noise * unit(rng);
  }
}

void SimulatedRobot::LowerToGround() {
  mjModel* m = model_.get();
  mjData* d = data_.get();
  // Lower a free-floating root until the lowest geom just touches z = 0.
  if (m->njnt > 0 && m->jnt_type[0] == mjJNT_FREE) {
    mj_kinematics(m, d);
    const double lowest = LowestGeomHeight(m, d);
    if (std::isfinite(lowest)) d->qpos[m->jnt_qposadr[0] + 2] -= lowest + 0.0005;  // in light contact
  }
  mj_forward(m, d);
}

void SimulatedRobot::Step(const double* ctrl) {
  mjModel* m = model_.get();
  mjData* d = data_.get();
  for (int i = 0; i < m->nu; i++) d->ctrl[i] = ctrl[i];
  double* f = d->xfrc_applied + 6 * push_body_;
  f[0] = f[1] = f[2] = 0;
  for (const Push& p : pushes_) {
    if (d->time >= p.time && d->time < p.time + p.duration) {
      const double norm = std::sqrt(p.dx * p.dx + p.dy * p.dy);
      f[0] += p.force * p.dx / norm;
      f[1] += p.force * p.dy / norm;
    }
  }
  mj_step(m, d);
}

double SimulatedRobot::TorsoHeight() const { return data_->xpos[3 * push_body_ + 2]; }

bool SimulatedRobot::Diverged() const { return data_->warning[mjWARN_BADQACC].number > 0; }

}  // namespace hmpc
