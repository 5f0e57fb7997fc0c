// StateEstimator on sensor streams with known truth: the humanoid held still in the harness (the bias), then
// let go to collapse on the floor under no control (contacts that touch, roll and slide), with accelerometer
// spikes, and the faults the estimator must name: readings not finite, out of range, stale or old, and motion
// while calibrating.
#include <cmath>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "runtime/estimation/contact_slide_meter.h"
#include "runtime/model/robot_models.h"
#include "runtime/sim/estimated_state.h"
#include "runtime/sim/simulated_robot.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

UniqueModel Humanoid() {
  std::string error;
  UniqueModel m =
      LoadSimulationModel(test::RobotModelPath(test::CompiledLibrary("stand")), SimulationModelOptions(), &error);
  INFO(error);
  REQUIRE(m);
  return m;
}

// The humanoid placed standing (seed 1: joints and root velocities perturbed), calibrated in the harness, then
// let go for `seconds` with no control. Returns the estimate's report against the truth.
EstimationReport Collapse(const EstimationSetup& setup, double seconds, EstimateStatus* status = nullptr,
                          double* bias_error = nullptr) {
  SimulatedRobot robot(Humanoid(), "torso");
  robot.ResetStanding(1);
  EstimatedState estimated(robot, setup);
  REQUIRE(estimated.ok());
  estimated.Calibrate(robot);
  REQUIRE(estimated.status().calibrated);
  if (bias_error != nullptr) {
    *bias_error = 0;
    for (int i = 0; i < 3; i++) {
      *bias_error = std::max(*bias_error, std::fabs(estimated.status().accel_bias[i] - estimated.true_accel_bias()[i]));
    }
  }
  State state;
  state.Allocate(robot.model());
  const std::vector<double> ctrl(robot.model()->nu, 0.0);
  for (int i = 0; i < std::lround(seconds / robot.model()->opt.timestep); i++) {
    estimated.Read(robot, &state);
    robot.Step(ctrl.data());
  }
  if (status != nullptr) *status = estimated.status();
  return estimated.report();
}

TEST_CASE("state estimator: the harness calibrates the accelerometer's bias, and a collapse is tracked",
          "[state_estimator]") {
  for (unsigned seed : {1u, 2u}) {
    EstimationSetup setup;
    setup.seed = seed;
    setup.sensors.accel_bias = 0.3;  // larger than the default, so that an uncalibrated bias would show
    double bias_error = 0;
    const EstimationReport report = Collapse(setup, 1.5, nullptr, &bias_error);
    INFO("seed " << seed << ": bias error " << bias_error << ", velocity " << report.velocity_rms << " RMS (max "
                 << report.velocity_max << "), horizontal max " << report.horizontal_max << ", height "
                 << report.height_rms << ", orientation " << report.orientation_max);
    // 500 readings of 0.05 m/s^2 noise: the mean's spread is 0.0022 per axis.
    CHECK(bias_error < 0.01);
    // Standing, then falling, rolling and sliding on the floor: bounds with a margin over what was measured
    // (velocity 0.084 m/s RMS, most of it where a body slides or strikes the floor and the no-slip prior is
    // wrong; position 1.8 cm at most).
    CHECK(report.velocity_rms < 0.15);
    CHECK(report.horizontal_max < 0.06);
    CHECK(report.height_rms < 0.02);
    CHECK(report.orientation_max < 1e-6);  // the IMU's orientation, turned by the encoders' kinematics
  }
}

TEST_CASE("state estimator: accelerometer spikes are removed and counted, and the estimate holds",
          "[state_estimator]") {
  EstimationSetup setup;
  setup.seed = 5;
  setup.sensors.outlier_probability = 0.01;
  setup.sensors.outlier_magnitude = 5;
  EstimateStatus status;
  const EstimationReport with_spikes = Collapse(setup, 1.5, &status);
  setup.sensors.outlier_probability = 0;
  const EstimationReport without = Collapse(setup, 1.5);
  INFO("velocity RMS " << with_spikes.velocity_rms << " with spikes, " << without.velocity_rms << " without; "
                       << status.outliers << " spikes removed of about 20 drawn");
  CHECK(status.outliers >= 15);
  CHECK(with_spikes.velocity_rms < without.velocity_rms * 1.25 + 0.005);
}

// Readings of the humanoid held still, one a millisecond from time 0; `lift` m above where it stands, and
// `harness`: the readings say the robot is held.
class HeldReadings {
 public:
  explicit HeldReadings(const SensorSpec& spec, double lift = 0, bool harness = false)
      : robot_(Humanoid(), "torso"), sensors_(robot_.model(), spec, 7), harness_(harness) {
    robot_.ResetStanding(0);
    held_.reset(mj_makeData(robot_.model()));
    mj_copyData(held_.get(), robot_.model(), robot_.data());
    held_->qpos[2] += lift;
  }
  SensorReading Next() { return Read(n_++ * 0.001); }
  // Another reading at the last one's time (the harness's clock stopped).
  SensorReading Again() { return Read((n_ - 1) * 0.001); }
  SensorReading Read(double time) {
    mjData* d = held_.get();
    d->time = time;
    mj_forward(robot_.model(), d);
    std::fill(d->qacc, d->qacc + robot_.model()->nv, 0.0);
    SensorReading r;
    sensors_.Read(robot_.model(), d, &r);
    r.held = harness_;
    return r;
  }
  const mjModel* model() const { return robot_.model(); }
  const mjData* data() const { return held_.get(); }
  void Skip(int readings) { n_ += readings; }

 private:
  SimulatedRobot robot_;
  RobotSensors sensors_;
  UniqueData held_;
  const bool harness_;
  long n_ = 0;
};

// 0.6 s of the robot standing still: the estimator calibrated.
void CalibrateStanding(HeldReadings* held, StateEstimator* estimator) {
  REQUIRE(estimator->ok());
  for (int i = 0; i < 600; i++) REQUIRE(estimator->Update(held->Next()));
  REQUIRE(estimator->status().calibrated);
}

TEST_CASE("state estimator: a robot in its harness, clear of the ground, keeps a zero velocity while its clock "
          "runs and while it stands still", "[state_estimator]") {
  SensorSpec spec;
  HeldReadings held(spec, 0.05, true);
  StateEstimator estimator(held.model(), spec, EstimatorOptions());
  REQUIRE(estimator.ok());
  for (int i = 0; i < 600; i++) REQUIRE(estimator.Update(held.Next()));
  REQUIRE(estimator.status().calibrated);
  State start, now;
  start.Allocate(held.model());
  now.Allocate(held.model());
  estimator.Estimate(&start);
  // Seconds of a planner's warm-up: the clock runs, then stands still (the readings repeat their time).
  for (int i = 0; i < 3000; i++) REQUIRE(estimator.Update(held.Next()));
  for (int i = 0; i < 2000; i++) REQUIRE(estimator.Update(held.Again()));
  estimator.Estimate(&now);
  const EstimateStatus& status = estimator.status();
  INFO("velocity " << now.qvel[0] << ", " << now.qvel[1] << ", " << now.qvel[2] << " m/s; moved "
                   << now.qpos[0] - start.qpos[0] << ", " << now.qpos[1] - start.qpos[1] << ", "
                   << now.qpos[2] - start.qpos[2] << " m; fault '" << status.fault << "'");
  CHECK(status.contacts == 0);  // hung clear of the ground: no contact says it is still
  CHECK(status.refused_readings == 0);
  CHECK(status.confident);      // the harness's word confirms the velocity
  for (int k = 0; k < 3; k++) {
    CHECK(std::fabs(now.qvel[k]) < 1e-3);
    CHECK(std::fabs(now.qpos[k] - start.qpos[k]) < 1e-3);
  }
  CHECK(estimator.time() == Approx(3.599));
  // Let go: the harness's word no longer confirms the velocity (contacts must, and there are none here).
  SensorReading released = held.Next();
  released.held = false;
  REQUIRE(estimator.Update(released));
  CHECK_FALSE(estimator.status().confident);
  // A reading that is not held may not repeat the last one's time.
  SensorReading free = held.Again();
  free.held = false;
  CHECK_FALSE(estimator.Update(free));
  CHECK(std::string(estimator.status().fault).find("refused a reading: not newer") == 0);
}

TEST_CASE("state estimator: a loaded foot that turns on the ground is not taken as still", "[state_estimator]") {
  // Standing still, calibrated; then on the right foot alone (the left one's force sensor reads nothing) while
  // the encoders say the right hip yaws at 2 rad/s: the foot turns about a point between its two capsules, whose
  // contacts imply IMU velocities 0.2 m/s and more apart. The median of the four falls on one capsule's pair;
  // none of them may be believed, or the estimate follows that capsule once it has disagreed with the
  // prediction for max_disagreement.
  SensorSpec spec;
  HeldReadings held(spec);
  StateEstimator estimator(held.model(), spec, EstimatorOptions());
  CalibrateStanding(&held, &estimator);
  REQUIRE(estimator.status().contacts > 0);
  const int hip_z = mj_name2id(held.model(), mjOBJ_JOINT, "right_hip_z");
  REQUIRE(hip_z >= 0);
  const int index = held.model()->jnt_dofadr[hip_z] - 6;
  const long slips_before = estimator.status().slips;
  State state;
  state.Allocate(held.model());
  for (int i = 0; i < 200; i++) {
    SensorReading r = held.Next();
    r.foot_force[1] = 0;
    r.joint_qvel[index] = 2;
    REQUIRE(estimator.Update(r));
    INFO("reading " << i << ": " << estimator.status().contacts << " contacts believed");
    CHECK(estimator.status().contacts == 0);
  }
  estimator.Estimate(&state);
  INFO("velocity " << state.qvel[0] << ", " << state.qvel[1] << ", " << state.qvel[2] << " m/s");
  CHECK(estimator.status().slips == slips_before + 200);
  for (int k = 0; k < 3; k++) CHECK(std::fabs(state.qvel[k]) < 0.01);
}

TEST_CASE("state estimator: feet that slide together unseen move the estimate, and the slide meter tells how far",
          "[state_estimator]") {
  // The readings of a robot standing still, while its truth glides along x at 0.1 m/s on both feet (no
  // acceleration for the IMU to feel, no contact to disagree): the estimator keeps it where it stood, and its
  // drift is the feet's slide, which ContactSlideMeter measures from the truth and the contacts believed.
  SensorSpec spec;
  HeldReadings held(spec);
  StateEstimator estimator(held.model(), spec, EstimatorOptions());
  CalibrateStanding(&held, &estimator);
  ContactSlideMeter slide(held.model());
  EstimateErrorMeter meter;
  const mjModel* m = held.model();
  State estimate;
  estimate.Allocate(m);
  std::vector<double> true_qpos(held.data()->qpos, held.data()->qpos + m->nq);
  const std::vector<double> true_qvel(m->nv, 0.0);
  const int readings = 200;
  for (int i = 0; i < readings; i++) {
    const SensorReading r = held.Next();
    REQUIRE(estimator.Update(r));
    REQUIRE(estimator.believed_contacts() > 0);
    true_qpos[0] = held.data()->qpos[0] + 0.1 * 0.001 * i;
    estimator.Estimate(&estimate);
    meter.Add(estimate.qpos.data(), estimate.qvel.data(), true_qpos.data(), true_qvel.data(), r.time, true);
    slide.Add(m, estimator, true_qpos.data());
  }
  EstimationReport report;
  meter.Fill(&report);
  slide.Fill(&report);
  INFO("drift " << report.horizontal_error[0] << ", " << report.horizontal_error[1] << " m; slide " << slide.slide()[0]
                << ", " << slide.slide()[1] << " m");
  // The first reading has none before it: 199 steps of 0.1 mm.
  CHECK(slide.slide()[0] == Approx(0.1 * 0.001 * (readings - 1)).epsilon(1e-9));
  CHECK(std::fabs(slide.slide()[1]) < 1e-12);
  CHECK(report.slide_measured);
  CHECK(report.contact_slide == Approx(0.0199).epsilon(1e-6));
  CHECK(report.horizontal_error[0] == Approx(-0.0199).margin(5e-4));
  CHECK(report.drift_less_slide < 5e-4);
  // A break forgets the reading before: the next one adds nothing.
  slide.Break();
  REQUIRE(estimator.Update(held.Next()));
  true_qpos[0] += 0.05;
  slide.Add(m, estimator, true_qpos.data());
  CHECK(slide.slide()[0] == Approx(0.0199).epsilon(1e-9));
}

TEST_CASE("state estimator: motion while calibrating starts the calibration again, and says so",
          "[state_estimator]") {
  SensorSpec spec;
  HeldReadings held(spec);
  StateEstimator estimator(held.model(), spec, EstimatorOptions());
  REQUIRE(estimator.ok());
  for (int i = 0; i < 300; i++) REQUIRE(estimator.Update(held.Next()));
  CHECK_FALSE(estimator.status().calibrated);
  CHECK(estimator.status().calibration_progress > 0.5);
  // A push: the body turns and accelerates for 20 ms.
  for (int i = 0; i < 20; i++) {
    SensorReading r = held.Next();
    r.imu_gyro[0] = 0.8;
    r.imu_accel[1] += 3;
    REQUIRE(estimator.Update(r));
  }
  CHECK(estimator.status().calibration_restarts >= 1);
  CHECK(std::string(estimator.status().fault).find("moved while calibrating") == 0);
  CHECK_FALSE(estimator.status().calibrated);
  CHECK_FALSE(estimator.status().confident);
  // Still again: calibrated once a whole still period (0.5 s) has passed.
  for (int i = 0; i < 450; i++) REQUIRE(estimator.Update(held.Next()));
  CHECK_FALSE(estimator.status().calibrated);
  for (int i = 0; i < 100; i++) REQUIRE(estimator.Update(held.Next()));
  CHECK(estimator.status().calibrated);
  CHECK(estimator.status().confident);
}

TEST_CASE("state estimator: readings not finite, out of range, for another robot, old or late are named",
          "[state_estimator]") {
  SensorSpec spec;
  HeldReadings held(spec);
  StateEstimator estimator(held.model(), spec, EstimatorOptions());
  CalibrateStanding(&held, &estimator);
  REQUIRE(estimator.status().confident);
  State before;
  before.Allocate(held.model());
  estimator.Estimate(&before);

  SensorReading r = held.Next();
  r.imu_accel[2] = NAN;
  CHECK_FALSE(estimator.Update(r));
  CHECK_FALSE(estimator.status().confident);
  CHECK(std::string(estimator.status().fault).find("refused a reading: not finite") == 0);
  r = held.Next();
  r.imu_gyro[1] = 1e3;  // rad/s: out of range
  CHECK_FALSE(estimator.Update(r));
  r = held.Next();
  r.joint_qpos.pop_back();  // sized for another robot
  CHECK_FALSE(estimator.Update(r));
  CHECK(estimator.status().refused_readings == 3);
  // The refused readings changed nothing.
  State after;
  after.Allocate(held.model());
  estimator.Estimate(&after);
  CHECK(after.qpos == before.qpos);

  // A reading not newer than the last: refused; a gap of 30 ms: taken, and the IMU named stale.
  const SensorReading good = held.Next();
  REQUIRE(estimator.Update(good));
  CHECK_FALSE(estimator.Update(good));
  CHECK(std::string(estimator.status().fault).find("refused a reading: not newer") == 0);
  held.Skip(30);
  REQUIRE(estimator.Update(held.Next()));
  CHECK(estimator.status().stale_gaps == 1);
  CHECK(std::string(estimator.status().fault).find("IMU stale") == 0);
  CHECK_FALSE(estimator.status().confident);
  // Good readings again: confident after the fault has aged 50 ms.
  for (int i = 0; i < 60; i++) REQUIRE(estimator.Update(held.Next()));
  CHECK(estimator.status().confident);
  estimator.Estimate(&after);
  CHECK(std::fabs(after.qvel[0]) < 0.01);
  CHECK(std::fabs(after.qpos[2] - before.qpos[2]) < 0.002);
}

TEST_CASE("state estimator: a sensor spec the model does not have is an error, not a crash", "[state_estimator]") {
  SensorSpec spec;
  spec.imu_body = "chest";
  UniqueModel m = Humanoid();
  StateEstimator estimator(m.get(), spec, EstimatorOptions());
  CHECK_FALSE(estimator.ok());
  CHECK(estimator.why() == "estimator: the model has no body 'chest' for the IMU");
  SensorReading r;
  CHECK_FALSE(estimator.Update(r));
}

}  // namespace
}  // namespace hmpc
