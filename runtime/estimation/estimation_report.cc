#include "runtime/estimation/estimation_report.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hmpc {

void EstimateErrorMeter::Add(const double* qpos, const double* qvel, const double* true_qpos,
                             const double* true_qvel, double time, bool confident) {
  EstimationReport& r = figures_;
  if (r.samples == 0) start_time_ = time;
  r.samples++;
  r.not_confident += !confident;
  double velocity = 0, angular = 0;
  for (int k = 0; k < 3; k++) {
    velocity += std::pow(qvel[k] - true_qvel[k], 2);
    angular += std::pow(qvel[3 + k] - true_qvel[3 + k], 2);
  }
  velocity_sq_ += velocity;
  angular_sq_ += angular;
  height_sq_ += std::pow(qpos[2] - true_qpos[2], 2);
  const double n = static_cast<double>(r.samples);
  r.velocity_rms = std::sqrt(velocity_sq_ / n);
  r.velocity_max = std::max(r.velocity_max, std::sqrt(velocity));
  if (confident) r.confident_velocity_max = std::max(r.confident_velocity_max, std::sqrt(velocity));
  r.angular_velocity_rms = std::sqrt(angular_sq_ / n);
  r.height_rms = std::sqrt(height_sq_ / n);
  r.horizontal_error[0] = qpos[0] - true_qpos[0];
  r.horizontal_error[1] = qpos[1] - true_qpos[1];
  r.horizontal_final = std::hypot(r.horizontal_error[0], r.horizontal_error[1]);
  r.horizontal_max = std::max(r.horizontal_max, r.horizontal_final);
  const double elapsed = time - start_time_;
  r.seconds = elapsed;
  r.drift_per_10s = elapsed > 1 ? r.horizontal_final * 10 / elapsed : 0;
  double difference[3];
  mju_subQuat(difference, qpos + 3, true_qpos + 3);
  r.orientation_max = std::max(r.orientation_max, mju_norm3(difference));
}

void EstimateErrorMeter::Fill(EstimationReport* report) const {
  const EstimationReport& f = figures_;
  report->samples = f.samples;
  report->not_confident = f.not_confident;
  report->velocity_rms = f.velocity_rms;
  report->velocity_max = f.velocity_max;
  report->confident_velocity_max = f.confident_velocity_max;
  report->angular_velocity_rms = f.angular_velocity_rms;
  report->height_rms = f.height_rms;
  report->horizontal_final = f.horizontal_final;
  report->horizontal_error[0] = f.horizontal_error[0];
  report->horizontal_error[1] = f.horizontal_error[1];
  report->horizontal_max = f.horizontal_max;
  report->drift_per_10s = f.drift_per_10s;
  report->seconds = f.seconds;
  report->orientation_max = f.orientation_max;
}

std::string DescribeEstimation(const EstimationReport& e) {
  char slide[160] = "";
  if (e.slide_measured) {
    std::snprintf(slide, sizeof(slide), " (the contacts it believed still slid %.1f cm meanwhile; the drift less "
                  "their slide %.1f cm)", 100 * e.contact_slide, 100 * e.drift_less_slide);
  }
  char line[1200];
  std::snprintf(line, sizeof(line),
                "root velocity error %.3f m/s RMS (max %.3f), drift %.1f cm (%.1f cm per 10 s, max %.1f cm)%s, height "
                "error %.1f mm RMS, orientation error %.2g rad max; %ld spikes removed, %ld updates refused a "
                "slipping contact, %ld readings refused, %ld of %ld estimates not confident (a confident one off by "
                "%.3f m/s at most); an update %.1f us median, %.1f us p99%s",
                e.velocity_rms, e.velocity_max, 100 * e.horizontal_final, 100 * e.drift_per_10s,
                100 * e.horizontal_max, slide, 1000 * e.height_rms, e.orientation_max, e.status.outliers,
                e.status.slips, e.status.refused_readings, e.not_confident, e.samples, e.confident_velocity_max,
                e.update_median_us, e.update_p99_us, e.calibrated ? "" : "; NOT CALIBRATED");
  return line;
}

JsonObject EstimationJson(const EstimationReport& e) {
  JsonObject est;
  est.Add("calibrated", e.calibrated)
      .Add("velocity_rms_m_s", e.velocity_rms)
      .Add("velocity_max_m_s", e.velocity_max)
      .Add("angular_velocity_rms_rad_s", e.angular_velocity_rms)
      .Add("height_rms_m", e.height_rms)
      .Add("drift_m", e.horizontal_final)
      .Add("drift_per_10s_m", e.drift_per_10s)
      .Add("horizontal_max_m", e.horizontal_max)
      .Add("drift_x_m", e.horizontal_error[0])
      .Add("drift_y_m", e.horizontal_error[1])
      .Add("orientation_max_rad", e.orientation_max)
      .Add("spikes_removed", static_cast<int>(e.status.outliers))
      .Add("slips", static_cast<int>(e.status.slips))
      .Add("refused_readings", static_cast<int>(e.status.refused_readings))
      .Add("not_confident", static_cast<int>(e.not_confident))
      .Add("confident_velocity_max_m_s", e.confident_velocity_max)
      .Add("samples", static_cast<int>(e.samples))
      .Add("update_median_us", e.update_median_us)
      .Add("update_p99_us", e.update_p99_us)
      .Add("update_max_us", e.update_max_us);
  if (e.slide_measured) {
    est.Add("contact_slide_m", e.contact_slide)
        .Add("drift_less_slide_m", e.drift_less_slide)
        .Add("drift_less_slide_per_10s_m", e.drift_less_slide_per_10s);
  }
  return est;
}

}  // namespace hmpc
