// How well a planning model predicts the simulated robot: from states of a recorded run, the planning model
// rolled forward open-loop under the run's own controls, against what the robot did.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

namespace hmpc {

/// A run of the simulated robot, one row per physics step: the state after the step and the control it applied.
struct RecordedRun {
  int nq = 0, nv = 0, nu = 0;
  double timestep = 0;  ///< seconds between rows
  std::vector<double> time, qpos, qvel, ctrl;
  /// Rows whose step had an external force on the robot (a push): a window that holds one is not compared.
  std::vector<char> pushed;

  void Append(const mjModel* m, const mjData* d);
  int rows() const { return static_cast<int>(time.size()); }
};

struct FidelityOptions {
  double step = 0.01;                          ///< the planning model's step (the scenarios' substep)
  std::vector<double> horizons = {0.1, 0.25, 0.5};  ///< seconds after a window's start
  double first = 0.5;                          ///< the first window starts here (seconds into the run)
  double every = 0.25;                         ///< windows start this far apart
  std::vector<std::string> bodies = {"torso", "right_foot", "left_foot"};  ///< compared, the first alone
};

/// Divergences in metres, per horizon: the first body's position, and the largest of the others'.
struct FidelityResult {
  std::vector<double> horizons;
  std::vector<double> torso_median, torso_max, feet_median, feet_max;
  int windows = 0;
};

/// Rolls `planning` forward from the run's states every `options.every` seconds, holding each recorded control
/// over the step it falls in, and compares the bodies' positions with the run's (positions computed in
/// `simulation`, the run's own model). False, and why, when a body is missing or the run is too short for one
/// window.
bool MeasurePredictionFidelity(const mjModel* planning, const mjModel* simulation, const RecordedRun& run,
                               const FidelityOptions& options, FidelityResult* result, std::string* error);

}  // namespace hmpc
