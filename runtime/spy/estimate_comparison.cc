#include "runtime/spy/estimate_comparison.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hmpc {

void EstimateComparison::Add(const lcmt_robot_state& state, bool truth, int64_t utime) {
  if (state.nq < 7 || state.nv < 6 || static_cast<int>(state.qpos.size()) < 7 || static_cast<int>(state.qvel.size()) < 6 ||
      state.sequence < 0) {
    return;  // no floating base: nothing to compare
  }
  Root root;
  root.sequence = state.sequence;
  std::copy(state.qpos.begin(), state.qpos.begin() + 7, root.qpos);
  std::copy(state.qvel.begin(), state.qvel.begin() + 3, root.qvel);
  const int slot = static_cast<int>(state.sequence % kRing);
  (truth ? truths_ : states_)[slot] = root;
  const Root& other = (truth ? states_ : truths_)[slot];
  if (other.sequence != state.sequence) return;
  const Root& estimate = truth ? other : root;
  const Root& real = truth ? root : other;
  Pair p{utime, 0, 0, 0, 0};
  double position_sq = 0;
  for (int k = 0; k < 3; k++) {
    p.velocity_sq += std::pow(estimate.qvel[k] - real.qvel[k], 2);
    position_sq += std::pow(estimate.qpos[k] - real.qpos[k], 2);
  }
  p.position = std::sqrt(position_sq);
  p.height_sq = std::pow(estimate.qpos[2] - real.qpos[2], 2);
  double difference[3];
  mju_subQuat(difference, estimate.qpos + 3, real.qpos + 3);
  p.orientation = mju_norm3(difference);
  pairs_.push_back(p);
  // Keep the window's pairs only (and the vector from growing without bound).
  const auto old = std::find_if(pairs_.begin(), pairs_.end(), [&](const Pair& q) { return q.utime >= utime - window_us_; });
  pairs_.erase(pairs_.begin(), old);
}

EstimateComparison::Figures EstimateComparison::Over(int64_t now_us) const {
  Figures f;
  double velocity_sq = 0, height_sq = 0;
  for (const Pair& p : pairs_) {
    if (p.utime < now_us - window_us_) continue;
    f.pairs++;
    velocity_sq += p.velocity_sq;
    height_sq += p.height_sq;
    f.position_max = std::max(f.position_max, p.position);
    f.orientation_max = std::max(f.orientation_max, p.orientation);
  }
  if (f.pairs > 0) {
    f.velocity_rms = std::sqrt(velocity_sq / f.pairs);
    f.height_rms = std::sqrt(height_sq / f.pairs);
  }
  return f;
}

std::string EstimateComparison::Line(int64_t now_us) const {
  const Figures f = Over(now_us);
  if (f.pairs == 0) return "";
  char line[300];
  std::snprintf(line, sizeof(line),
                "estimate vs truth (HMPC_STATE against HMPC_TRUTH, last %g s, %ld pairs): root velocity error %.3f m/s "
                "RMS, position error %.1f cm max, height error %.1f mm RMS, orientation error %.2g rad max\n",
                window_us_ / 1e6, f.pairs, f.velocity_rms, 100 * f.position_max, 1000 * f.height_rms, f.orientation_max);
  return line;
}

}  // namespace hmpc
