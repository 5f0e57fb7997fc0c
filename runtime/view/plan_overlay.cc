#include "runtime/view/plan_overlay.h"

#include <cstdio>

#include "runtime/view/robot_ghost.h"

namespace hmpc {
namespace {

// One colour per path, in the order of kPathBodies.
constexpr const char* kPathBodies[] = {"torso", "right_hand", "left_hand", "right_foot", "left_foot"};
constexpr float kPathColours[][4] = {
    {1.0f, 0.9f, 0.2f, 1}, {0.3f, 0.8f, 1.0f, 1}, {0.3f, 1.0f, 0.5f, 1}, {1.0f, 0.4f, 0.4f, 1}, {0.8f, 0.5f, 1.0f, 1}};

}  // namespace

PlanOverlay::PlanOverlay(const mjModel* model) : model_(model), data_(mj_makeData(model)) {
  for (const char* name : kPathBodies) bodies_.push_back(mj_name2id(model, mjOBJ_BODY, name));
}

void PlanOverlay::SetPolicy(const lcmt_policy& policy) {
  if (policy.nq != model_->nq || policy.knots < 1 || policy.qpos_size != policy.knots * policy.nq) return;
  knots_ = policy.knots;
  paths_.assign(static_cast<size_t>(knots_) * bodies_.size() * 3, 0);
  for (int k = 0; k < knots_; k++) {
    mju_copy(data_->qpos, policy.qpos.data() + static_cast<size_t>(k) * model_->nq, model_->nq);
    mj_kinematics(model_, data_.get());
    for (size_t b = 0; b < bodies_.size(); b++) {
      if (bodies_[b] < 0) continue;
      mju_copy3(&paths_[(k * bodies_.size() + b) * 3], data_->xpos + 3 * bodies_[b]);
    }
  }
  last_qpos_.assign(policy.qpos.end() - model_->nq, policy.qpos.end());
}

void PlanOverlay::AddTo(const mjvOption& option, bool paths, bool ghost, mjvScene* scene) {
  if (knots_ == 0) return;
  for (size_t b = 0; b < bodies_.size() && paths; b++) {
    if (bodies_[b] < 0) continue;
    for (int k = 0; k + 1 < knots_ && scene->ngeom < scene->maxgeom; k++) {
      const double* from = &paths_[(k * bodies_.size() + b) * 3];
      const double* to = &paths_[((k + 1) * bodies_.size() + b) * 3];
      mjvGeom* g = scene->geoms + scene->ngeom++;
      const mjtNum size[3] = {0, 0, 0};
      // Lines (their width in pixels): a software renderer draws a capsule per segment at a cost.
      mjv_initGeom(g, mjGEOM_LINE, size, nullptr, nullptr, kPathColours[b]);
      mjv_makeConnector(g, mjGEOM_LINE, 3, from[0], from[1], from[2], to[0], to[1], to[2]);
      g->category = mjCAT_DECOR;
    }
  }
  if (!ghost) return;
  // The ghost: the robot's own geoms at the plan's last knot, translucent.
  AddRobotGhost(model_, data_.get(), option, last_qpos_.data(), nullptr, scene);
}

void AddParameterTargets(const BehaviorLibrary& library, const std::vector<double>& parameters, mjvScene* scene) {
  if (static_cast<int>(parameters.size()) != library.parameter_dim) return;
  const float colour[4] = {1.0f, 0.2f, 0.6f, 0.8f};
  for (const ParameterDefinition& p : library.parameters) {
    if (p.value.size() != 3 || p.unit != "m" || scene->ngeom >= scene->maxgeom) continue;
    mjvGeom* g = scene->geoms + scene->ngeom++;
    const mjtNum size[3] = {0.035, 0, 0};
    mjtNum pos[3];
    mju_copy3(pos, parameters.data() + p.offset);
    mjv_initGeom(g, mjGEOM_SPHERE, size, pos, nullptr, colour);
    g->category = mjCAT_DECOR;
    std::snprintf(g->label, sizeof(g->label), "%s", p.name.c_str());
  }
}

}  // namespace hmpc
