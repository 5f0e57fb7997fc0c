#include "runtime/sim/state_trace.h"

#include <cmath>
#include <cstdio>

#include "runtime/sim/ground_contact.h"

namespace hmpc {

StateTrace::StateTrace(const mjModel* m, double seconds, double interval, const EstimatedState* estimate)
    : estimate_(estimate),
      model_(m),
      interval_(interval),
      torso_(mj_name2id(m, mjOBJ_BODY, "torso")),
      right_foot_(mj_name2id(m, mjOBJ_BODY, "right_foot")),
      left_foot_(mj_name2id(m, mjOBJ_BODY, "left_foot")) {
  for (int k = 0; k < kLimbs; k++) limbs_[k] = mj_name2id(m, mjOBJ_BODY, kLimbNames[k]);
  for (int j = 0; j < m->njnt; j++) {
    if (m->jnt_type[j] == mjJNT_HINGE || m->jnt_type[j] == mjJNT_SLIDE) joints_.push_back(j);
  }
  if (estimate_ != nullptr) estimated_.Allocate(m);
  const size_t capacity = static_cast<size_t>(std::ceil(seconds / interval)) + 2;
  rows_.resize(capacity * Columns());
  costs_.resize(capacity);
}

void StateTrace::Record(const mjData* d, int cost) {
  if (next_ >= 0 && d->time < next_ - 1e-9) return;
  if (count_ >= costs_.size()) return;
  next_ = (next_ < 0 ? d->time : next_) + interval_;
  double* row = rows_.data() + count_ * Columns();
  const int root = torso_ >= 0 ? torso_ : 1;
  row[0] = d->time;
  row[1] = d->xpos[3 * root + 2];
  for (int k = 0; k < 3; k++) row[2 + k] = d->subtree_com[3 * root + k];
  for (int k = 0; k < 3; k++) row[5 + k] = right_foot_ >= 0 ? d->xpos[3 * right_foot_ + k] : 0;
  for (int k = 0; k < 3; k++) row[8 + k] = left_foot_ >= 0 ? d->xpos[3 * left_foot_ + k] : 0;
  row[11] = TouchesGround(model_, d, right_foot_);
  row[12] = TouchesGround(model_, d, left_foot_);
  // Heading of the torso in the ground plane (degrees from +x).
  row[13] = std::atan2(d->xmat[9 * root + 3], d->xmat[9 * root + 0]) * 180 / M_PI;
  row[14] = d->ncon;
  // How the torso lies: its up (z) and forward (x) axes' world z (1, 0 standing; 0, 1 on the back; 0, -1 on the
  // front), then where the bodies are that a get-up puts down and lifts (0 for a body the model lacks).
  row[15] = d->xmat[9 * root + 8];
  row[16] = d->xmat[9 * root + 6];
  // The pelvis's up axis: upright when sitting or standing, level or pointing down in a plank or a bear stance.
  row[17] = limbs_[kPelvis] >= 0 ? d->xmat[9 * limbs_[kPelvis] + 8] : 0;
  for (int k = 0; k < kLimbs; k++) {
    for (int i = 0; i < 3; i++) row[18 + 3 * k + i] = limbs_[k] >= 0 ? d->xpos[3 * limbs_[k] + i] : 0;
  }
  for (size_t k = 0; k < joints_.size(); k++) row[kFixedColumns + k] = d->qpos[model_->jnt_qposadr[joints_[k]]];
  if (estimate_ != nullptr) {
    double* e = row + kFixedColumns + joints_.size();
    estimate_->LastEstimate(&estimated_);
    for (int k = 0; k < 3; k++) {
      e[k] = estimated_.qpos[k];
      e[3 + k] = d->qpos[k];
      e[6 + k] = estimated_.qvel[k];
      e[9 + k] = d->qvel[k];
    }
    e[12] = estimate_->status().confident;
    e[13] = estimate_->status().contacts;
  }
  costs_[count_] = cost;
  count_++;
}

bool StateTrace::Write(const std::string& path, const std::vector<std::string>& cost_names, std::string* error) const {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    *error = "cannot write the trace '" + path + "'";
    return false;
  }
  std::fprintf(f, "time,cost,torso_z,com_x,com_y,com_z,right_foot_x,right_foot_y,right_foot_z,left_foot_x,left_foot_y,"
                  "left_foot_z,right_foot_contact,left_foot_contact,heading_deg,contacts,torso_up_z,torso_forward_z,"
                  "pelvis_up_z");
  for (const char* limb : kLimbNames) std::fprintf(f, ",%s_x,%s_y,%s_z", limb, limb, limb);
  for (int j : joints_) {
    const char* name = mj_id2name(model_, mjOBJ_JOINT, j);
    if (name) {
      std::fprintf(f, ",qpos_%s", name);
    } else {
      std::fprintf(f, ",qpos_joint%d", j);
    }
  }
  if (estimate_ != nullptr) {
    std::fprintf(f, ",est_x,est_y,est_z,true_x,true_y,true_z,est_vx,est_vy,est_vz,true_vx,true_vy,true_vz,"
                    "est_confident,est_contacts");
  }
  std::fprintf(f, "\n");
  for (size_t i = 0; i < count_; i++) {
    const double* row = rows_.data() + i * Columns();
    const int c = costs_[i];
    std::fprintf(f, "%.3f,%s", row[0], c >= 0 && c < static_cast<int>(cost_names.size()) ? cost_names[c].c_str() : "?");
    for (int k = 1; k < Columns(); k++) std::fprintf(f, ",%.4f", row[k]);
    std::fprintf(f, "\n");
  }
  const bool ok = std::fclose(f) == 0;
  if (!ok) *error = "cannot write the trace '" + path + "'";
  return ok;
}

}  // namespace hmpc
