// The simulated robot's sensors: the IMU's drift-free orientation and angular velocity, its accelerometer's
// bias and noise (their statistics over many readings), spikes at their rate, the encoders, the feet's contact
// force, and the same readings from the same seed.
#include <cmath>
#include <string>

#include <catch2/catch.hpp>

#include "compiler/robot_description_loader.h"
#include "runtime/cli/robot_catalog.h"
#include "runtime/sim/robot_sensors.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

// A 2 kg box ("pelvis") resting on the floor on its own foot ("right_foot" and "left_foot" as two pads), with
// one hinge so that there is an encoder.
const char* const kBoxXml = R"(
<mujoco>
  <option timestep="0.001"/>
  <worldbody>
    <geom type="plane" size="5 5 0.1"/>
    <body name="pelvis" pos="0 0 0.1">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.05" mass="2"/>
      <body name="right_foot" pos="0 -0.05 -0.07">
        <geom type="box" size="0.03 0.03 0.02" mass="0.5"/>
      </body>
      <body name="left_foot" pos="0 0.05 -0.07">
        <geom type="box" size="0.03 0.03 0.02" mass="0.5"/>
      </body>
      <body name="flap" pos="0.12 0 0">
        <joint name="flap" type="hinge" axis="0 1 0"/>
        <geom type="box" size="0.01 0.01 0.01" mass="0.01"/>
      </body>
    </body>
  </worldbody>
</mujoco>)";

struct Box {
  UniqueModel model;
  UniqueData data;
};

// The box settled on the floor (2 s of physics).
Box SettledBox() {
  char error[1000] = "";
  const std::string path = test::WriteTemporaryModel("sensor_box.xml", kBoxXml);
  Box b{UniqueModel(mj_loadXML(path.c_str(), nullptr, error, sizeof(error))), nullptr};
  INFO(error);
  REQUIRE(b.model);
  b.data.reset(mj_makeData(b.model.get()));
  for (int i = 0; i < 2000; i++) mj_step(b.model.get(), b.data.get());
  return b;
}

SensorSpec Spec(double accel_noise, double accel_bias) {
  SensorSpec spec;
  spec.accel_noise = accel_noise;
  spec.accel_bias = accel_bias;
  return spec;
}

TEST_CASE("sensors at rest: the accelerometer reads gravity plus its bias with the stated noise, the gyro zero",
          "[sensors]") {
  Box box = SettledBox();
  const SensorSpec spec = Spec(0.05, 0.1);
  RobotSensors sensors(box.model.get(), spec, 7);
  INFO(sensors.why());
  REQUIRE(sensors.ok());
  SensorReading r;
  const int n = 4000;
  double sum[3] = {0, 0, 0}, square[3] = {0, 0, 0};
  for (int i = 0; i < n; i++) {
    mj_step(box.model.get(), box.data.get());
    sensors.Read(box.model.get(), box.data.get(), &r);
    for (int k = 0; k < 3; k++) {
      const double e = r.imu_accel[k] - (k == 2 ? 9.81 : 0) - sensors.accel_bias()[k];
      sum[k] += e;
      square[k] += e * e;
      CHECK(std::abs(r.imu_gyro[k]) < 1e-6);
    }
  }
  for (int k = 0; k < 3; k++) {
    INFO("axis " << k);
    // The mean error within 4 standard errors (0.05 / sqrt(4000) = 0.0008) of zero; the spread within 5 %.
    CHECK(std::abs(sum[k] / n) < 4 * 0.05 / std::sqrt(n) + 1e-3);
    CHECK(std::sqrt(square[k] / n) == Approx(0.05).epsilon(0.05));
  }
  // The bias is drawn per seed: another seed, another bias; the same seed, the same readings.
  RobotSensors other(box.model.get(), spec, 8);
  CHECK(other.accel_bias()[0] != sensors.accel_bias()[0]);
  Box a = SettledBox(), b = SettledBox();
  RobotSensors sa(a.model.get(), spec, 3), sb(b.model.get(), spec, 3);
  SensorReading ra, rb;
  for (int i = 0; i < 100; i++) {
    mj_step(a.model.get(), a.data.get());
    mj_step(b.model.get(), b.data.get());
    sa.Read(a.model.get(), a.data.get(), &ra);
    sb.Read(b.model.get(), b.data.get(), &rb);
    for (int k = 0; k < 3; k++) REQUIRE(ra.imu_accel[k] == rb.imu_accel[k]);
  }
}

TEST_CASE("sensors: orientation and angular velocity are the body's own, the feet carry the weight", "[sensors]") {
  Box box = SettledBox();
  RobotSensors sensors(box.model.get(), Spec(0, 0), 1);
  REQUIRE(sensors.ok());
  // Spinning about z at 2 rad/s in the air (gravity off): the gyro reads it, the quaternion is the state's
  // after the step (the free joint's, the box being the root), not the stale xquat of the step's start.
  box.model->opt.gravity[2] = 0;
  box.data->qpos[2] = 1;
  box.data->qvel[5] = 2;
  mj_step(box.model.get(), box.data.get());
  SensorReading r;
  sensors.Read(box.model.get(), box.data.get(), &r);
  CHECK(r.imu_gyro[2] == Approx(2).margin(1e-9));
  for (int i = 0; i < 4; i++) CHECK(r.imu_quat[i] == Approx(box.data->qpos[3 + i]).margin(1e-12));
  CHECK(r.joint_qpos.size() == 1);
  CHECK(r.joint_qpos[0] == box.data->qpos[7]);
  CHECK(r.foot_force == std::vector<double>{0, 0});  // in the air
  // Resting: the two pads carry the whole weight (3.01 kg).
  Box rest = SettledBox();
  sensors.Read(rest.model.get(), rest.data.get(), &r);
  CHECK(r.foot_force[0] + r.foot_force[1] == Approx(3.01 * 9.81).epsilon(0.02));
  CHECK(r.foot_force[0] == Approx(r.foot_force[1]).epsilon(0.05));
}

TEST_CASE("sensors: spikes at their rate and size, noisy encoders, a body the model lacks refused", "[sensors]") {
  Box box = SettledBox();
  SensorSpec spec = Spec(0, 0);
  spec.outlier_probability = 0.01;
  spec.outlier_magnitude = 20;
  spec.encoder_position_noise = 0.001;
  RobotSensors sensors(box.model.get(), spec, 11);
  SensorReading r;
  int spikes = 0;
  double encoder_square = 0;
  const int n = 20000;
  for (int i = 0; i < n; i++) {
    sensors.Read(box.model.get(), box.data.get(), &r);
    double largest = 0;
    for (int k = 0; k < 3; k++) largest = std::max(largest, std::abs(r.imu_accel[k] - (k == 2 ? 9.81 : 0)));
    CHECK((largest > 19) == r.accel_outlier);
    spikes += r.accel_outlier;
    encoder_square += std::pow(r.joint_qpos[0] - box.data->qpos[7], 2);
  }
  CHECK(spikes == Approx(200).margin(45));  // 1 % of 20000, within 3 standard deviations
  CHECK(std::sqrt(encoder_square / n) == Approx(0.001).epsilon(0.05));
  SensorSpec wrong;
  wrong.imu_body = "pelvs";
  RobotSensors refused(box.model.get(), wrong, 1);
  CHECK_FALSE(refused.ok());
  CHECK(refused.why() == "sensors: the model has no body 'pelvs' for the IMU");
}

TEST_CASE("sensors: the humanoid's description declares the seed's set, and it reads the standing robot",
          "[sensors]") {
  const RobotDescription* humanoid = FindRobotDescription("humanoid/humanoid.xml");
  INFO(BuiltinRobotErrors());
  REQUIRE(humanoid);
  CHECK(humanoid->sensors.imu_body == "pelvis");
  CHECK(humanoid->sensors.accel_noise == 0.05);
  CHECK(humanoid->sensors.feet == std::vector<std::string>{"right_foot", "left_foot"});
  const std::string path = test::RobotModelPath(test::CompiledLibrary("stand"));
  char error[1000] = "";
  UniqueModel m(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  REQUIRE(m);
  UniqueData d(mj_makeData(m.get()));
  RobotSensors sensors(m.get(), humanoid->sensors, 1);
  INFO(sensors.why());
  REQUIRE(sensors.ok());
  mj_forward(m.get(), d.get());
  SensorReading r;
  sensors.Read(m.get(), d.get(), &r);
  CHECK(static_cast<int>(r.joint_qpos.size()) == m->nq - 7);
  CHECK(static_cast<int>(r.joint_qvel.size()) == m->nv - 6);
}

TEST_CASE("sensors: on the humanoid, whose pelvis's inertial frame is turned, the IMU reads the body's frame at "
          "the state after a step", "[sensors]") {
  const std::string path = test::RobotModelPath(test::CompiledLibrary("stand"));
  char error[1000] = "";
  UniqueModel m(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  REQUIRE(m);
  UniqueData d(mj_makeData(m.get()));
  SensorSpec spec;
  spec.accel_noise = spec.accel_bias = 0;
  RobotSensors sensors(m.get(), spec, 1);
  REQUIRE(sensors.ok());
  // Turning and moving: every joint and the root.
  for (int i = 0; i < m->nv; i++) d->qvel[i] = 0.3 * std::sin(1.0 + i);
  mj_forward(m.get(), d.get());
  mj_step(m.get(), d.get());
  SensorReading r;
  sensors.Read(m.get(), d.get(), &r);
  // The truth from the state after the step, computed on a copy.
  UniqueData fresh(mj_makeData(m.get()));
  mj_copyData(fresh.get(), m.get(), d.get());
  mj_forward(m.get(), fresh.get());
  const int pelvis = mj_name2id(m.get(), mjOBJ_BODY, "pelvis");
  std::vector<double> jacr(3 * m->nv);
  mj_jacBody(m.get(), fresh.get(), nullptr, jacr.data(), pelvis);
  double omega_world[3] = {0, 0, 0}, omega_body[3];
  for (int k = 0; k < 3; k++) {
    for (int j = 0; j < m->nv; j++) omega_world[k] += jacr[k * m->nv + j] * fresh->qvel[j];
  }
  mju_mulMatTVec(omega_body, fresh->xmat + 9 * pelvis, omega_world, 3, 3);
  for (int k = 0; k < 3; k++) {
    CHECK(r.imu_gyro[k] == Approx(omega_body[k]).margin(1e-9));
  }
  for (int k = 0; k < 4; k++) CHECK(r.imu_quat[k] == Approx(fresh->xquat[4 * pelvis + k]).margin(1e-12));
}

TEST_CASE("sensors: reading them leaves the simulation bit for bit as it was", "[sensors]") {
  // MuJoCo's next step depends on the last bits of what its data holds (mj_kinematics on it before mj_step
  // changes the step's result at 1e-14): the sensors compute on a data of their own.
  const std::string path = test::RobotModelPath(test::CompiledLibrary("stand"));
  char error[1000] = "";
  UniqueModel m(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  REQUIRE(m);
  RobotSensors sensors(m.get(), SensorSpec(), 1);
  std::vector<double> final_qpos[2];
  for (int read = 0; read < 2; read++) {
    UniqueData d(mj_makeData(m.get()));
    d->qpos[2] = 1.3;
    for (int i = 0; i < m->nv; i++) d->qvel[i] = 0.1 * std::sin(i);
    mj_forward(m.get(), d.get());
    SensorReading r;
    for (int step = 0; step < 800; step++) {
      for (int u = 0; u < m->nu; u++) d->ctrl[u] = 0.3 * std::sin(0.01 * step + u);
      if (read == 1) sensors.Read(m.get(), d.get(), &r);
      mj_step(m.get(), d.get());
    }
    final_qpos[read].assign(d->qpos, d->qpos + m->nq);
  }
  CHECK(final_qpos[0] == final_qpos[1]);
}

TEST_CASE("sensors: the description's section is checked as strictly as the rest", "[sensors]") {
  auto check = [](const std::string& sensors, RobotDescription* r) {
    compiler::Diagnostics diagnostics;
    compiler::ParseRobotDescription("robot.yaml", "model: humanoid/humanoid.xml\nsensors:\n" + sensors, &diagnostics, r);
    return diagnostics.FormatText();
  };
  RobotDescription r;
  CHECK(check("  accel_noise: 0.2\n  outlier_probability: 0.001\n", &r).empty());
  CHECK(r.sensors.accel_noise == 0.2);
  CHECK(r.sensors.outlier_probability == 0.001);
  CHECK(r.sensors.imu_body == "pelvis");  // what it does not say keeps the default
  CHECK_THAT(check("  imu_body: pelvs\n", &r),
             Catch::Contains("robot.yaml:3:13: error: imu_body: the model has no body 'pelvs' (did you mean 'pelvis'?)"));
  CHECK_THAT(check("  feet: [right_fot]\n", &r), Catch::Contains("feet: the model has no body 'right_fot'"));
  CHECK_THAT(check("  accel_noise: -1\n", &r), Catch::Contains("accel_noise: expected a number in [0, 100], found -1"));
  CHECK_THAT(check("  outlier_probability: 2\n", &r), Catch::Contains("outlier_probability: expected a number in [0, 1]"));
  CHECK_THAT(check("  acel_noise: 1\n", &r), Catch::Contains("unknown key 'acel_noise' (did you mean 'accel_noise'?)"));
}

}  // namespace
}  // namespace hmpc
