// The simulated robot: MuJoCo physics on the robot's own model, with scheduled pushes.
#pragma once

#include <string>
#include <vector>

#include "runtime/model/robot_models.h"
#include "runtime/model/state.h"
#include "runtime/sim/push.h"

namespace hmpc {

class SimulatedRobot {
 public:
  /// `model` is the simulation model (the robot keeps its own, stiffer contacts). Pushes act on `push_body`.
  SimulatedRobot(UniqueModel model, const std::string& push_body);

  /// Puts the robot in its standing pose: the model's qpos0 lowered until the feet touch the ground, then
  /// perturbed reproducibly by `seed` (joint angles by up to `joint_noise` rad, root velocities by up to
  /// `velocity_noise`). Seed 0 leaves the pose unperturbed.
  void ResetStanding(unsigned seed, double joint_noise = 0.05, double velocity_noise = 0.1);
  /// Lying on the back (front facing up) or on the front, head toward -x / +x, joints perturbed by `seed` as
  /// in ResetStanding, lowered into light contact with the floor.
  void ResetLying(unsigned seed, bool on_back);

  void SetPushes(std::vector<Push> pushes) { pushes_ = std::move(pushes); }
  /// Applies ctrl (nu values) and advances one physics step.
  void Step(const double* ctrl);

  const mjModel* model() const { return model_.get(); }
  const mjData* data() const { return data_.get(); }
  mjData* mutable_data() { return data_.get(); }
  double time() const { return data_->time; }
  /// Height of the push body (the torso) above the ground.
  double TorsoHeight() const;
  /// Reads the state into `state` (allocated for this model).
  void ReadState(State* state) const { state->FromData(data_.get()); }
  /// True if MuJoCo reported an unstable simulation.
  bool Diverged() const;

 private:
  void Perturb(unsigned seed, double joint_noise, double velocity_noise);
  void LowerToGround();
  UniqueModel model_;
  UniqueData data_;
  int push_body_;
  std::vector<Push> pushes_;
};

}  // namespace hmpc
