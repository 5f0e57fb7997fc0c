// Benchmark (not a test; run `build/bin/hmpc_bench "benchmark: one knot*"`): one knot's planning derivatives
// (A, B and the sensor Jacobians C, D, as the planner asks for them) with each planning contact model, at a
// standing, a single-support and a lying state of the humanoid, on one core; the robot's own mj_step in the
// same rounds is the machine's speed. Figures go to BENCHMARKS.md.
#include <mujoco/mujoco.h>

#include <chrono>
#include <cstdio>
#include <vector>

#include <catch2/catch.hpp>

#include "runtime/cli/robot_catalog.h"
#include "runtime/cost/residual_sensor.h"
#include "runtime/model/planning_dynamics.h"
#include "runtime/sim/simulated_robot.h"
#include "runtime/util/statistics.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

struct KnotModel {
  UniqueModel model;
  UniqueData data;
  std::vector<double> A, B, C, D;
};

KnotModel Load(const BehaviorLibrary& library, PlanningContacts contacts) {
  std::string error;
  PlanningModelOptions options;
  REQUIRE(ResolvePlanningContacts(library, contacts, &options, &error));
  KnotModel k;
  k.model = LoadPlanningModel(test::RobotModelPath(library), library, options, &error);
  INFO(error);
  REQUIRE(k.model);
  std::vector<int> ids;
  REQUIRE(ResolveObjects(k.model.get(), library, &ids, &error));
  BindResidual(k.model.get(), library, ids);
  k.data.reset(mj_makeData(k.model.get()));
  const int nv = k.model->nv, nu = k.model->nu, ns = k.model->nsensordata;
  k.A.resize(4 * nv * nv);
  k.B.resize(2 * nv * nu);
  k.C.resize(ns * 2 * nv);
  k.D.resize(ns * nu);
  const std::vector<double> parameters = library.DefaultParameters();
  std::copy(parameters.begin(), parameters.end(), k.data->userdata + kUserdataParameters);
  k.model->opt.timestep = 0.01;
  return k;
}

}  // namespace

TEST_CASE("benchmark: one knot's planning derivatives, smooth and MuJoCo contacts", "[benchmark]") {
  const BehaviorLibrary& library = test::CompiledLibrary("humanoid");
  KnotModel smooth = Load(library, PlanningContacts::kSmooth);
  KnotModel mujoco = Load(library, PlanningContacts::kMujoco);
  std::string error;
  SimulatedRobot robot(LoadSimulationModel(test::RobotModelPath(library), SimulationModelOptions(), &error), "torso");
  const mjModel* rm = robot.model();

  // The three states, each in the cost the behaviors plan in there.
  struct Knot {
    std::vector<double> qpos, qvel, ctrl;
    int cost;
  };
  std::vector<Knot> knots;
  for (int pose = 0; pose < 3; pose++) {
    if (pose == 2) {
      robot.ResetLying(3, true);
    } else {
      robot.ResetStanding(3);
    }
    Knot k;
    k.qpos.assign(robot.data()->qpos, robot.data()->qpos + rm->nq);
    k.qvel.assign(robot.data()->qvel, robot.data()->qvel + rm->nv);
    if (pose == 1) {
      k.qpos[rm->jnt_qposadr[mj_name2id(rm, mjOBJ_JOINT, "left_hip_y")]] = -0.6;
      k.qpos[rm->jnt_qposadr[mj_name2id(rm, mjOBJ_JOINT, "left_knee")]] = -0.9;
    }
    k.ctrl.assign(rm->nu, 0.1);
    k.cost = library.CostIndex(pose == 0 ? "stand" : pose == 1 ? "l_stance" : "lying");
    knots.push_back(k);
  }

  auto time_knot = [&](KnotModel& k, const Knot& knot) {
    mjModel* m = k.model.get();
    mjData* d = k.data.get();
    constexpr int kCalls = 20;
    double total = 0;
    for (int i = 0; i < kCalls; i++) {
      mju_copy(d->qpos, knot.qpos.data(), m->nq);
      mju_copy(d->qvel, knot.qvel.data(), m->nv);
      mju_copy(d->ctrl, knot.ctrl.data(), m->nu);
      d->userdata[kUserdataCostIndex] = knot.cost;
      const auto start = std::chrono::steady_clock::now();
      PlanningTransitionDerivatives(m, d, 1e-6, false, k.A.data(), k.B.data(), k.C.data(), k.D.data());
      total += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    }
    return total / kCalls;
  };
  UniqueData robot_data(mj_makeData(rm));
  auto time_robot_step = [&]() {
    robot.ResetStanding(3);
    mju_copy(robot_data->qpos, robot.data()->qpos, rm->nq);
    mju_zero(robot_data->qvel, rm->nv);
    constexpr int kSteps = 200;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < kSteps; i++) mj_step(rm, robot_data.get());
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count() / kSteps;
  };

  // Alternating rounds, so that the machine's speed falls on both models alike.
  std::vector<double> smooth_ms[3], mujoco_ms[3], smooth_all, mujoco_all, ratio, robot_us;
  for (int round = 0; round < 31; round++) {
    robot_us.push_back(time_robot_step());
    double s_sum = 0, m_sum = 0;
    for (int p = 0; p < 3; p++) {
      smooth_ms[p].push_back(time_knot(smooth, knots[p]));
      mujoco_ms[p].push_back(time_knot(mujoco, knots[p]));
      s_sum += smooth_ms[p].back();
      m_sum += mujoco_ms[p].back();
    }
    smooth_all.push_back(s_sum / 3);
    mujoco_all.push_back(m_sum / 3);
    ratio.push_back(s_sum / m_sum);
  }
  const char* names[3] = {"standing", "single support", "lying"};
  std::printf("one knot's derivatives (ms, one core, 31 rounds of 20 per state; robot mj_step median %.1f us):\n",
              Median(robot_us));
  for (int p = 0; p < 3; p++) {
    std::printf("  %-15s smooth %.3f (p10 %.3f, p90 %.3f)  mujoco %.3f (p10 %.3f, p90 %.3f)\n", names[p],
                Median(smooth_ms[p]), Quantile(smooth_ms[p], 0.1), Quantile(smooth_ms[p], 0.9),
                Median(mujoco_ms[p]), Quantile(mujoco_ms[p], 0.1), Quantile(mujoco_ms[p], 0.9));
  }
  std::printf("  mean of the three: smooth %.3f, mujoco %.3f; per-round ratio smooth / mujoco %.3f (p10 %.3f, p90 %.3f)\n",
              Median(smooth_all), Median(mujoco_all), Median(ratio), Quantile(ratio, 0.1), Quantile(ratio, 0.9));
  CHECK(Median(ratio) < 1);
}

}  // namespace hmpc
