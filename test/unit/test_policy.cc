// The linear feedback policy: tangent-space state difference on a free joint, interpolation in time, behavior
// outside the horizon, clamping, and no allocation while evaluating.
#include <catch2/catch.hpp>

#include <cmath>

#include "runtime/model/robot_models.h"
#include "runtime/policy/linear_feedback_policy.h"
#include "test/fixtures/allocation_counter.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

// A free-floating box with one actuated hinge: nq = 8, nv = 7, nu = 1.
const char* kFreeBodyXml = R"(
<mujoco>
  <worldbody>
    <body name="base" pos="0 0 1">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.1" mass="1"/>
      <body name="arm">
        <joint name="hinge" type="hinge" axis="0 0 1"/>
        <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02" mass="0.1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="hinge" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
)";

UniqueModel FreeBodyModel() {
  std::string error;
  UniqueModel m(mj_loadXML(test::WriteTemporaryModel("free.xml", kFreeBodyXml).c_str(), nullptr, nullptr, 0));
  REQUIRE(m);
  REQUIRE(m->nq == 8);
  REQUIRE(m->nv == 7);
  return m;
}

TEST_CASE("state difference on a free joint is the rotation vector in the body frame", "[policy]") {
  UniqueModel m = FreeBodyModel();
  PolicyEvaluator evaluator(m.get());
  std::vector<double> q_ref = {0.1, -0.2, 1.0, std::cos(0.3), 0, 0, std::sin(0.3), 0.4};  // yaw 0.6 rad
  const double omega[3] = {0.05, -0.02, 0.03};
  std::vector<double> q = q_ref;
  // q = q_ref * exp(omega): rotate in the local frame, as mj_integratePos does, and move the position.
  std::vector<double> v(7, 0.0);
  v[0] = 0.01;
  v[1] = 0.02;
  v[2] = -0.03;
  v[3] = omega[0];
  v[4] = omega[1];
  v[5] = omega[2];
  v[6] = 0.25;
  mj_integratePos(m.get(), q.data(), v.data(), 1.0);
  const std::vector<double> qvel(7, 0.0), qvel_ref(7, 0.0);
  std::vector<double> dx(14);
  evaluator.StateDifference(q.data(), qvel.data(), nullptr, q_ref.data(), qvel_ref.data(), nullptr, dx.data());
  for (int i = 0; i < 7; i++) CHECK(dx[i] == Approx(v[i]).margin(1e-12));
  for (int i = 7; i < 14; i++) CHECK(dx[i] == 0.0);

  // The same rotation reached through the other hemisphere of the quaternion (q and -q) is no difference.
  std::vector<double> q_flipped = q;
  for (int k = 3; k < 7; k++) q_flipped[k] = -q_flipped[k];
  evaluator.StateDifference(q_flipped.data(), qvel.data(), nullptr, q.data(), qvel_ref.data(), nullptr, dx.data());
  for (int i = 3; i < 6; i++) CHECK(std::fabs(dx[i]) < 1e-9);
}

LinearFeedbackPolicy ThreeKnotPolicy(const mjModel* m) {
  LinearFeedbackPolicy p;
  p.Allocate(m, 3);
  const double q0[8] = {0, 0, 1, 1, 0, 0, 0, 0};
  for (int i = 0; i < 3; i++) {
    p.time[i] = 1.0 + 0.1 * i;
    for (int k = 0; k < 8; k++) p.qpos[i * 8 + k] = q0[k];
    p.qpos[i * 8 + 7] = 0.2 * i;  // hinge angle ramps
    p.qvel[i * 7 + 6] = 2.0;
    p.ctrl[i] = 0.1 * (i + 1);
    p.feedback[i * 14 + 6] = -1.0 - i;  // gain on the hinge angle
  }
  p.Finalize(m);
  return p;
}

TEST_CASE("policy interpolates reference and gains linearly in time", "[policy]") {
  UniqueModel m = FreeBodyModel();
  const LinearFeedbackPolicy p = ThreeKnotPolicy(m.get());
  PolicyEvaluator evaluator(m.get());
  double u = 0;
  // On the reference: u = u_ref(t).
  std::vector<double> q(p.qpos.begin(), p.qpos.begin() + 8), v(7, 0.0);
  v[6] = 2.0;
  q[7] = 0.1;  // halfway between knots 0 and 1
  evaluator.Evaluate(p, 1.05, q.data(), v.data(), nullptr, &u);
  CHECK(u == Approx(0.15));
  // Off the reference by 0.05 rad at the midpoint: gain interpolates to -1.5.
  q[7] = 0.15;
  evaluator.Evaluate(p, 1.05, q.data(), v.data(), nullptr, &u);
  CHECK(u == Approx(0.15 - 1.5 * 0.05));
  // Exactly at knot 2 (the last).
  q[7] = 0.4;
  evaluator.Evaluate(p, 1.2, q.data(), v.data(), nullptr, &u);
  CHECK(u == Approx(0.3));
}

TEST_CASE("policy holds its first and last knot outside the horizon and clamps to the control range", "[policy]") {
  UniqueModel m = FreeBodyModel();
  const LinearFeedbackPolicy p = ThreeKnotPolicy(m.get());
  PolicyEvaluator evaluator(m.get());
  std::vector<double> q(p.qpos.begin(), p.qpos.begin() + 8), v(7, 0.0);
  v[6] = 2.0;
  double u = 0;
  evaluator.Evaluate(p, 0.0, q.data(), v.data(), nullptr, &u);  // before the first knot
  CHECK(u == Approx(0.1));
  q[7] = 0.4 + 0.1;
  evaluator.Evaluate(p, 50.0, q.data(), v.data(), nullptr, &u);  // long past the last knot
  CHECK(u == Approx(0.3 - 3.0 * 0.1).margin(1e-12));
  q[7] = 0.4 - 1.0;  // a large error saturates
  evaluator.Evaluate(p, 1.2, q.data(), v.data(), nullptr, &u);
  CHECK(u == 1.0);
  q[7] = 0.4 + 1.0;
  evaluator.Evaluate(p, 1.2, q.data(), v.data(), nullptr, &u);
  CHECK(u == -1.0);
  LinearFeedbackPolicy empty;
  empty.Allocate(m.get(), 3);
  empty.knots = 0;
  u = 5;
  evaluator.Evaluate(empty, 1.0, q.data(), v.data(), nullptr, &u);
  CHECK(u == 0.0);
}

TEST_CASE("policy evaluation does not allocate", "[policy]") {
  UniqueModel m = FreeBodyModel();
  const LinearFeedbackPolicy p = ThreeKnotPolicy(m.get());
  PolicyEvaluator evaluator(m.get());
  std::vector<double> q(p.qpos.begin(), p.qpos.begin() + 8), v(7, 0.0);
  double u = 0;
  const size_t before = test::AllocationCount();
  for (int i = 0; i < 1000; i++) {
    q[7] = 0.001 * i;
    evaluator.Evaluate(p, 1.0 + 0.0003 * i, q.data(), v.data(), nullptr, &u);
  }
  CHECK(test::AllocationCount() == before);
}

}  // namespace
}  // namespace hmpc
