// LCM messages: every type survives encode and decode; state and policy convert both ways exactly; malformed
// messages are refused with the reason. The controller takes only good, newer policies, falls back when none is
// fresh, and recovers.
#include <mujoco/mujoco.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "hmpc/lcmt_control.hpp"
#include "hmpc/lcmt_heartbeat.hpp"
#include "hmpc/lcmt_operator_command.hpp"
#include "hmpc/lcmt_planner_status.hpp"
#include "runtime/lcm/planner_settings_message.h"
#include "hmpc/lcmt_policy.hpp"
#include "hmpc/lcmt_robot_state.hpp"
#include "hmpc/lcmt_sensors.hpp"
#include "runtime/control/policy_controller.h"
#include "runtime/lcm/policy_message.h"
#include "runtime/lcm/sensor_message.h"
#include "runtime/lcm/state_message.h"
#include "runtime/model/model_search_path.h"
#include "runtime/model/robot_models.h"
#include "test/fixtures/allocation_counter.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

template <typename T>
T RoundTrip(const T& in) {
  const int size = in.getEncodedSize();
  std::vector<uint8_t> buffer(size);
  REQUIRE(in.encode(buffer.data(), 0, size) == size);
  T out;
  REQUIRE(out.decode(buffer.data(), 0, size) == size);
  // A truncated buffer never decodes.
  T partial;
  CHECK(partial.decode(buffer.data(), 0, size - 1) < 0);
  return out;
}

UniqueModel Humanoid() {
  std::string path, error;
  REQUIRE(ResolveModelPath(kDefaultRobotModel, &path, &error));
  UniqueModel m = LoadSimulationModel(path, SimulationModelOptions(), &error);
  REQUIRE(m);
  return m;
}

// A policy with distinct values everywhere, for model m.
LinearFeedbackPolicy MakePolicy(const mjModel* m, int knots, uint64_t sequence) {
  LinearFeedbackPolicy p;
  p.Allocate(m, knots);
  for (int k = 0; k < knots; k++) p.time[k] = 1.0 + 0.03 * k;
  for (size_t i = 0; i < p.qpos.size(); i++) p.qpos[i] = 0.01 * std::sin(i);
  for (int k = 0; k < knots; k++) {
    p.qpos[k * m->nq + 2] = 1.2;
    p.qpos[k * m->nq + 3] = 1;  // unit root quaternion
    p.qpos[k * m->nq + 4] = p.qpos[k * m->nq + 5] = p.qpos[k * m->nq + 6] = 0;
  }
  for (size_t i = 0; i < p.qvel.size(); i++) p.qvel[i] = 0.02 * std::cos(i);
  for (size_t i = 0; i < p.ctrl.size(); i++) p.ctrl[i] = 0.1 * std::sin(3.0 * i);
  for (size_t i = 0; i < p.feedback.size(); i++) p.feedback[i] = 1e-3 * std::cos(0.7 * i);
  p.plan_time = 1.0;
  p.sequence = sequence;
  p.Finalize(m);
  return p;
}

lcmt_policy PolicyMessage(const mjModel* m, int knots, uint64_t sequence, double plan_time = 1.0) {
  LinearFeedbackPolicy p = MakePolicy(m, knots, sequence);
  p.plan_time = plan_time;
  for (int k = 0; k < knots; k++) p.time[k] = plan_time + 0.03 * k;
  State from;
  from.Allocate(m);
  lcmt_policy msg;
  FillPolicyMessage(p, from, {"0123456789abcdef", 3, "stand"}, 42, &msg);
  return msg;
}

}  // namespace

TEST_CASE("every LCM type survives encode and decode", "[lcm]") {
  lcmt_heartbeat h;
  h.utime = 12;
  h.process = "plan";
  h.pid = 77;
  h.sequence = 5;
  h.status = "planning stand";
  const lcmt_heartbeat h2 = RoundTrip(h);
  CHECK(h2.process == "plan");
  CHECK(h2.status == "planning stand");
  CHECK(h2.pid == 77);

  lcmt_control c;
  c.utime = 1;
  c.state_time = 2.5;
  c.state_sequence = 9;
  c.policy_sequence = -1;
  c.mode = lcmt_control::MODE_FALLBACK;
  c.nu = 3;
  c.ctrl = {0.1, -0.2, 0.3};
  const lcmt_control c2 = RoundTrip(c);
  CHECK(c2.ctrl == c.ctrl);
  CHECK(c2.mode == lcmt_control::MODE_FALLBACK);

  lcmt_operator_command o;
  o.id = 4;
  o.kind = lcmt_operator_command::SET_PARAMETER;
  o.parameter = "look_target";
  o.nvalues = 3;
  o.values = {1, 2, 3};
  const lcmt_operator_command o2 = RoundTrip(o);
  CHECK(o2.values == o.values);
  CHECK(o2.parameter == "look_target");

  lcmt_planner_status s{};
  s.ncosts = 2;
  s.cost_names = {"stand", "walk"};
  s.active_cost = "stand";
  s.nterms = 2;
  s.term_name = {"a", "b"};
  s.term_weight = {1, 2};
  s.term_cost = {0.5, 0.25};
  s.paused = true;
  s.command_message = "weight set";
  IlqgOptions planned;
  planned.schedule.knots = 24;
  planned.schedule.horizon = 0.7;
  planned.max_substep = 0.01;
  planned.fd_stride = 1;
  planned.sweeps = 5;
  planned.line_search_batch = 2;
  planned.predict_transitions = false;
  FillPlannerSettings(planned, PlanningContacts::kSmooth, 2, &s);
  const lcmt_planner_status s2 = RoundTrip(s);
  CHECK(s2.term_name == s.term_name);
  CHECK(s2.term_cost == s.term_cost);
  CHECK(s2.paused);
  // The planner's settings come back as they went; the threads are reported, not read back.
  CHECK(s2.threads == 2);
  PlannerSettings read;
  read.threads = 7;
  REQUIRE(PlannerSettingsFromStatus(s2, &read));
  CHECK(read.knots == 24);
  CHECK(read.horizon == 0.7);
  CHECK(read.max_substep == 0.01);
  CHECK(read.fd_stride == 1);
  CHECK(read.sweeps == 5);
  CHECK(read.line_search_batch == 2);
  CHECK(read.predict_transitions == false);
  CHECK(read.planning_contacts == PlanningContacts::kSmooth);
  CHECK(read.threads == 7);
  CHECK_FALSE(read.plan_ahead);  // not in the status: left unset
  // A status without settings (zeros) changes nothing.
  lcmt_planner_status empty{};
  PlannerSettings untouched;
  CHECK_FALSE(PlannerSettingsFromStatus(empty, &untouched));
  CHECK_FALSE(untouched.knots);
  CHECK_FALSE(untouched.sweeps);
  // A log from before the contacts were recorded keeps the other settings and leaves the contacts unset;
  // contacts there are none of make the settings unreadable.
  lcmt_planner_status old = s2;
  old.planning_contacts = "";
  PlannerSettings from_old;
  REQUIRE(PlannerSettingsFromStatus(old, &from_old));
  CHECK(from_old.knots == 24);
  CHECK_FALSE(from_old.planning_contacts);
  old.planning_contacts = "soft";
  PlannerSettings from_bad;
  CHECK_FALSE(PlannerSettingsFromStatus(old, &from_bad));
  CHECK_FALSE(from_bad.knots);

  UniqueModel m = Humanoid();
  UniqueData d(mj_makeData(m.get()));
  d->qpos[2] = 1.3;
  mj_forward(m.get(), d.get());
  lcmt_robot_state r;
  FillStateMessage(m.get(), d.get(), 8, 99, &r);
  const lcmt_robot_state r2 = RoundTrip(r);
  CHECK(r2.qpos == r.qpos);
  CHECK(r2.qvel == r.qvel);

  const lcmt_policy p = PolicyMessage(m.get(), 4, 7);
  const lcmt_policy p2 = RoundTrip(p);
  CHECK(p2.feedback == p.feedback);
  CHECK(p2.spec_hash == "0123456789abcdef");
}

TEST_CASE("robot state message: exact round trip, refusals", "[lcm]") {
  UniqueModel m = Humanoid();
  UniqueData d(mj_makeData(m.get()));
  d->qpos[2] = 1.3;
  d->qpos[10] = 0.2;
  d->qvel[12] = -0.4;
  mj_forward(m.get(), d.get());
  lcmt_robot_state msg;
  FillStateMessage(m.get(), d.get(), 8, 99, &msg);
  CHECK(msg.nq == m->nq);
  CHECK(msg.nv == m->nv);
  State state;
  state.Allocate(m.get());
  std::string why;
  REQUIRE(StateFromMessage(msg, m.get(), &state, &why));
  CHECK(state.qpos == std::vector<double>(d->qpos, d->qpos + m->nq));
  CHECK(state.qvel == std::vector<double>(d->qvel, d->qvel + m->nv));

  lcmt_robot_state bad = msg;
  bad.qvel[3] = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(StateFromMessage(bad, m.get(), &state, &why));
  CHECK(why.find("not finite") != std::string::npos);
  bad = msg;
  bad.nq = 7;
  bad.qpos.resize(7);
  CHECK_FALSE(StateFromMessage(bad, m.get(), &state, &why));
  CHECK(why.find("nq=7") != std::string::npos);
}

TEST_CASE("sensor message: exact round trip, another robot's sizes refused", "[lcm]") {
  UniqueModel m = Humanoid();
  UniqueData d(mj_makeData(m.get()));
  d->qvel[7] = 0.3;
  mj_forward(m.get(), d.get());
  RobotSensors sensors(m.get(), SensorSpec(), 4);
  REQUIRE(sensors.ok());
  SensorReading r;
  sensors.Read(m.get(), d.get(), &r);
  lcmt_sensors msg;
  FillSensorMessage(r, true, 12, 34, &msg);
  const lcmt_sensors back = RoundTrip(msg);
  CHECK(back.held);
  CHECK(back.sequence == 12);
  SensorReading r2;
  std::string why;
  REQUIRE(SensorReadingFromMessage(back, m->nq - 7, m->nv - 6, 2, &r2, &why));
  CHECK(r2.time == r.time);
  CHECK(std::vector<double>(r2.imu_quat, r2.imu_quat + 4) == std::vector<double>(r.imu_quat, r.imu_quat + 4));
  CHECK(std::vector<double>(r2.imu_accel, r2.imu_accel + 3) == std::vector<double>(r.imu_accel, r.imu_accel + 3));
  CHECK(r2.joint_qvel == r.joint_qvel);
  CHECK(r2.foot_force == r.foot_force);
  CHECK_FALSE(SensorReadingFromMessage(back, m->nq - 7, m->nv - 6, 3, &r2, &why));
  CHECK(why == "sensor message for another robot: 21 joint positions, 21 velocities, 2 feet (this robot: 21, 21, 3; "
               "an IMU of 4 and 3 values)");
}

TEST_CASE("policy message: exact round trip and refusals", "[lcm]") {
  UniqueModel m = Humanoid();
  const LinearFeedbackPolicy original = MakePolicy(m.get(), 5, 11);
  State from;
  from.Allocate(m.get());
  lcmt_policy msg;
  FillPolicyMessage(original, from, {"hash", 2, "stand"}, 1, &msg);
  LinearFeedbackPolicy back;
  std::string why;
  REQUIRE(PolicyFromMessage(msg, m.get(), &back, &why));
  CHECK(back.knots == 5);
  CHECK(back.time == original.time);
  CHECK(back.qpos == original.qpos);
  CHECK(back.feedback == original.feedback);
  CHECK(back.qpos_step == original.qpos_step);
  CHECK(back.sequence == 11);

  struct Bad {
    const char* what;
    void (*spoil)(lcmt_policy*);
    const char* message;
  };
  const std::vector<Bad> cases = {
      {"NaN gain", [](lcmt_policy* p) { p->feedback[17] = std::nan(""); }, "not finite"},
      {"infinite control", [](lcmt_policy* p) { p->ctrl[0] = INFINITY; }, "not finite"},
      {"knots out of order", [](lcmt_policy* p) { p->time[2] = p->time[1]; }, "do not increase"},
      {"arrays too short", [](lcmt_policy* p) { p->qpos_size -= 1; p->qpos.pop_back(); }, "do not match"},
      {"another model", [](lcmt_policy* p) { p->nu = 3; }, "nu=3"},
      {"no knots", [](lcmt_policy* p) { p->knots = 0; }, "0 knots"},
  };
  for (const Bad& c : cases) {
    lcmt_policy spoiled = msg;
    c.spoil(&spoiled);
    INFO(c.what);
    CHECK_FALSE(PolicyFromMessage(spoiled, m.get(), &back, &why));
    CHECK(why.find(c.message) != std::string::npos);
  }
}

TEST_CASE("controller: newer good policies only, fallback when none is fresh, recovery", "[lcm][control]") {
  UniqueModel m = Humanoid();
  ControllerOptions options;
  PolicyController controller(m.get(), options);
  State state;
  state.Allocate(m.get());
  UniqueData d(mj_makeData(m.get()));
  state.FromData(d.get());
  state.time = 1.0;
  std::vector<double> ctrl(m->nu);

  ControlTick tick = controller.Compute(state, ctrl.data());
  CHECK(tick.mode == ControlMode::kFallback);
  CHECK(std::string(tick.reason) == "no policy yet: holding the posture with damping");

  std::string why;
  REQUIRE(controller.OfferPolicy(PolicyMessage(m.get(), 4, 5, 1.0), &why));
  tick = controller.Compute(state, ctrl.data());
  CHECK(tick.mode == ControlMode::kPolicy);
  CHECK(tick.policy_sequence == 5);

  // Older or repeated sequences and malformed policies are refused, and the good one stays in use.
  CHECK_FALSE(controller.OfferPolicy(PolicyMessage(m.get(), 4, 5, 1.0), &why));
  CHECK(why.find("not newer") != std::string::npos);
  CHECK_FALSE(controller.OfferPolicy(PolicyMessage(m.get(), 4, 3, 1.0), &why));
  lcmt_policy nan = PolicyMessage(m.get(), 4, 6, 1.0);
  nan.qvel[0] = std::nan("");
  CHECK_FALSE(controller.OfferPolicy(nan, &why));
  CHECK(controller.accepted() == 1);
  CHECK(controller.rejected() == 3);
  CHECK(controller.Compute(state, ctrl.data()).policy_sequence == 5);

  // No new policy for longer than max_policy_age: the last policy's final-knot law, whatever the time.
  std::vector<double> final_law(m->nu), later_law(m->nu);
  state.time = 1.0 + options.max_policy_age + 0.01;
  tick = controller.Compute(state, final_law.data());
  CHECK(tick.mode == ControlMode::kFallback);
  CHECK(std::string(tick.reason) == "policy stale: holding the last policy's final knot");
  state.time = 50;
  controller.Compute(state, later_law.data());
  CHECK(final_law == later_law);
  for (double u : final_law) CHECK(std::isfinite(u));

  // Before any policy, the fallback holds the posture with damping, opposing motion.
  PolicyController fresh(m.get(), options);
  state.qvel[6] = 1.0;  // the first hinge moves
  tick = fresh.Compute(state, ctrl.data());
  CHECK(tick.mode == ControlMode::kFallback);
  int actuator = -1;
  for (int i = 0; i < m->nu; i++) {
    if (m->jnt_dofadr[m->actuator_trnid[2 * i]] == 6) actuator = i;
  }
  REQUIRE(actuator >= 0);
  CHECK(ctrl[actuator] < 0);

  // A fresh policy brings the controller back; the tick allocates nothing.
  REQUIRE(controller.OfferPolicy(PolicyMessage(m.get(), 4, 9, state.time), &why));
  const size_t before = test::AllocationCount();
  tick = controller.Compute(state, ctrl.data());
  CHECK(test::AllocationCount() == before);
  CHECK(tick.mode == ControlMode::kPolicy);
  CHECK(tick.policy_sequence == 9);
}

}  // namespace hmpc
