#include "runtime/sim/estimated_state.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "runtime/util/statistics.h"

namespace hmpc {

EstimatedState::EstimatedState(const SimulatedRobot& robot, const EstimationSetup& setup)
    : sensors_(robot.model(), setup.sensors, setup.seed),
      estimator_(robot.model(), setup.sensors, setup.estimator),
      held_(mj_makeData(robot.model())),
      calibration_seconds_(setup.estimator.calibration_seconds),
      shadow_(setup.shadow),
      slide_(robot.model()) {
  update_us_.reserve(kTimedUpdates);
  // The robot starts on its start mark: the estimator is told where that is, as a real robot's would be.
  start_x_ = robot.data()->qpos[0];
  start_y_ = robot.data()->qpos[1];
  estimator_.SetStartMark(start_x_, start_y_);
}

void EstimatedState::Calibrate(const SimulatedRobot& robot) {
  const mjModel* m = robot.model();
  mjData* d = held_.get();
  mj_copyData(d, m, robot.data());
  std::fill(d->qvel, d->qvel + m->nv, 0.0);
  const double dt = m->opt.timestep;
  // The calibration's readings, one a step, end one step before the run's first: the estimator sees one
  // stream of readings, the harness's and then the run's.
  const int steps = static_cast<int>(std::ceil(calibration_seconds_ / dt)) + 2;
  for (int n = 0; n < steps; n++) {
    d->time = robot.time() - (steps - n) * dt;
    mj_forward(m, d);
    std::fill(d->qacc, d->qacc + m->nv, 0.0);  // held: the harness takes what would accelerate it
    // Not marked held (SensorReading::held): this harness ends with the calibration, where the estimator
    // already takes the velocity as zero, so the mark would change only the last reading's arithmetic.
    sensors_.Read(m, d, &reading_);
    estimator_.Update(reading_);
  }
  report_.calibration_seconds = steps * dt;
}

EstimationReport EstimatedState::report() const {
  EstimationReport r = report_;
  meter_.Fill(&r);
  slide_.Fill(&r);
  r.update_median_us = Median(update_us_);
  r.update_p99_us = Quantile(update_us_, 0.99);
  r.update_max_us = update_us_.empty() ? 0 : *std::max_element(update_us_.begin(), update_us_.end());
  return r;
}

void EstimatedState::Read(const SimulatedRobot& robot, State* state) {
  robot.ReadState(state);
  const mjModel* m = robot.model();
  const mjData* truth = robot.data();
  if (read_once_ && truth->time == reading_.time) {  // read at this time already (the planner's copy)
    estimator_.Estimate(state);
    return;
  }
  read_once_ = true;
  sensors_.Read(m, truth, &reading_);
  const auto start = std::chrono::steady_clock::now();
  estimator_.Update(reading_);
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  if (update_us_.size() < update_us_.capacity()) update_us_.push_back(us);
  estimator_.Estimate(state);

  report_.status = estimator_.status();
  report_.calibrated = report_.status.calibrated;
  if (!report_.status.calibrated) return;
  meter_.Add(state->qpos.data(), state->qvel.data(), truth->qpos, truth->qvel, truth->time,
             report_.status.confident);
  slide_.Add(m, estimator_, truth->qpos);
}

}  // namespace hmpc
