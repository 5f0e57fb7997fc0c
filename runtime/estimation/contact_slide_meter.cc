#include "runtime/estimation/contact_slide_meter.h"

#include <cmath>
#include <utility>

namespace hmpc {

ContactSlideMeter::ContactSlideMeter(const mjModel* m) : current_(mj_makeData(m)), previous_(mj_makeData(m)) {}

void ContactSlideMeter::Add(const mjModel* m, const StateEstimator& estimator, const double* true_qpos) {
  std::swap(current_, previous_);
  mjData* now = current_.get();
  const mjData* before = previous_.get();
  mju_copy(now->qpos, true_qpos, m->nq);
  mj_kinematics(m, now);
  const int n = estimator.believed_contacts();
  if (have_previous_ && n > 0) {
    // Positions, not velocities: how far each point went between the two readings, whatever the integrator.
    double mean[2] = {0, 0};
    for (int i = 0; i < n; i++) {
      const StateEstimator::BelievedContact& c = estimator.believed_contact(i);
      double at_now[3], at_before[3];
      mju_mulMatVec(at_now, now->xmat + 9 * c.body, c.local, 3, 3);
      mju_mulMatVec(at_before, before->xmat + 9 * c.body, c.local, 3, 3);
      for (int k = 0; k < 2; k++) {
        mean[k] += (now->xpos[3 * c.body + k] + at_now[k] - before->xpos[3 * c.body + k] - at_before[k]) / n;
      }
    }
    for (int k = 0; k < 2; k++) slide_[k] += mean[k];
  }
  have_previous_ = true;
}

void ContactSlideMeter::Fill(EstimationReport* report) const {
  report->contact_slide = std::hypot(slide_[0], slide_[1]);
  // The estimate moves against the slide: error = estimate - truth, about -slide when the prior is all of it.
  report->drift_less_slide =
      std::hypot(report->horizontal_error[0] + slide_[0], report->horizontal_error[1] + slide_[1]);
  report->drift_less_slide_per_10s = report->seconds > 1 ? report->drift_less_slide * 10 / report->seconds : 0;
  report->slide_measured = true;
}

}  // namespace hmpc
