// How far the points the estimator took as still truly moved: the part of its drift that no no-slip prior can
// see, measured against the simulator's truth.
#pragma once

#include <mujoco/mujoco.h>

#include "runtime/estimation/estimation_report.h"
#include "runtime/estimation/state_estimator.h"
#include "runtime/model/robot_models.h"

namespace hmpc {

/// Sums, reading by reading, the mean horizontal displacement of the contact points whose no-slip prior the
/// estimator's last update used, each point fixed in its body and placed by the true states of this reading
/// and the one before. A foot that slides while the estimator believes it still moves the estimate by as
/// much the other way: the drift less this slide is the estimator's own error. No allocation after
/// construction.
class ContactSlideMeter {
 public:
  /// `m`: the robot's model (the estimator's body numbering).
  explicit ContactSlideMeter(const mjModel* m);

  /// The estimator has just taken the reading whose true configuration is `true_qpos`.
  void Add(const mjModel* m, const StateEstimator& estimator, const double* true_qpos);
  /// The next Add has no reading before it to measure from (a reading skipped or held).
  void Break() { have_previous_ = false; }

  /// The summed slide, world x and y, m.
  const double* slide() const { return slide_; }
  /// Sets `contact_slide` and `drift_less_slide` of a report whose error figures are filled.
  void Fill(EstimationReport* report) const;

 private:
  UniqueData current_, previous_;
  bool have_previous_ = false;
  double slide_[2] = {0, 0};
};

}  // namespace hmpc
