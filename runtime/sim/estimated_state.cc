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
      shadow_(setup.shadow) {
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
    sensors_.Read(m, d, &reading_);
    estimator_.Update(reading_);
  }
  report_.calibration_seconds = steps * dt;
}

EstimationReport EstimatedState::report() const {
  EstimationReport r = report_;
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
  if (report_.samples == 0) start_time_ = truth->time;
  report_.samples++;
  report_.not_confident += !report_.status.confident;
  double velocity = 0, angular = 0;
  for (int k = 0; k < 3; k++) {
    velocity += std::pow(state->qvel[k] - truth->qvel[k], 2);
    angular += std::pow(state->qvel[3 + k] - truth->qvel[3 + k], 2);
  }
  velocity_sq_ += velocity;
  angular_sq_ += angular;
  height_sq_ += std::pow(state->qpos[2] - truth->qpos[2], 2);
  const double n = static_cast<double>(report_.samples);
  report_.velocity_rms = std::sqrt(velocity_sq_ / n);
  report_.velocity_max = std::max(report_.velocity_max, std::sqrt(velocity));
  if (report_.status.confident) {
    report_.confident_velocity_max = std::max(report_.confident_velocity_max, std::sqrt(velocity));
  }
  report_.angular_velocity_rms = std::sqrt(angular_sq_ / n);
  report_.height_rms = std::sqrt(height_sq_ / n);
  report_.horizontal_final = std::hypot(state->qpos[0] - truth->qpos[0], state->qpos[1] - truth->qpos[1]);
  report_.horizontal_max = std::max(report_.horizontal_max, report_.horizontal_final);
  const double elapsed = truth->time - start_time_;
  report_.drift_per_10s = elapsed > 1 ? report_.horizontal_final * 10 / elapsed : 0;
  double difference[3];
  mju_subQuat(difference, state->qpos.data() + 3, truth->qpos + 3);
  report_.orientation_max = std::max(report_.orientation_max, mju_norm3(difference));
}

}  // namespace hmpc
