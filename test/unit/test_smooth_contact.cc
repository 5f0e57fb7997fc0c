// The smooth planning contact model: its description's checks, its implicit step, and its Jacobians (skipped
// stages and the closed-form control Jacobian) against plain central differences of the same step, at standing,
// single-support and lying states.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "compiler/robot_description_loader.h"
#include "runtime/cli/robot_catalog.h"
#include "runtime/cost/residual_sensor.h"
#include "runtime/model/planning_dynamics.h"
#include "runtime/sim/simulated_robot.h"
#include "test/fixtures/numerical_differentiation.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

struct SmoothModel {
  UniqueModel model;
  UniqueData data;
};

SmoothModel LoadSmoothHumanoid(const BehaviorLibrary& library) {
  std::string error;
  PlanningModelOptions options;
  REQUIRE(ResolvePlanningContacts(library, PlanningContacts::kSmooth, &options, &error));
  SmoothModel s;
  s.model = LoadPlanningModel(test::RobotModelPath(library), library, options, &error);
  INFO(error);
  REQUIRE(s.model);
  s.data.reset(mj_makeData(s.model.get()));
  return s;
}

// The states the planner differentiates at: standing on both feet, on the right foot with the left leg
// lifted, and lying on the back.
enum class Pose { kStanding, kSingleSupport, kLying };

void Place(const mjModel* m, Pose pose, mjData* d) {
  std::string error;
  UniqueModel robot_model = LoadSimulationModel(test::RobotModelPath(test::CompiledLibrary("humanoid")),
                                                SimulationModelOptions(), &error);
  REQUIRE(robot_model);
  SimulatedRobot robot(std::move(robot_model), "torso");
  if (pose == Pose::kLying) {
    robot.ResetLying(3, true);
  } else {
    robot.ResetStanding(3);
  }
  mju_copy(d->qpos, robot.data()->qpos, m->nq);
  mju_copy(d->qvel, robot.data()->qvel, m->nv);
  if (pose == Pose::kSingleSupport) {
    d->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "left_hip_y")]] = -0.6;
    d->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "left_knee")]] = -0.9;
  }
  std::mt19937 random(7);
  std::uniform_real_distribution<double> ctrl(-0.3, 0.3);
  for (int i = 0; i < m->nu; i++) d->ctrl[i] = ctrl(random);
}

double MaxAbs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

// max |a - b| over max(1, max |b|).
double RelativeError(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0;
  for (size_t i = 0; i < a.size(); i++) e = std::max(e, std::fabs(a[i] - b[i]));
  return e / std::max(1.0, MaxAbs(b));
}

TEST_CASE("smooth contacts: the step's Jacobians match central differences of the whole step", "[smooth_contact]") {
  const BehaviorLibrary& library = test::CompiledLibrary("humanoid");
  SmoothModel s = LoadSmoothHumanoid(library);
  mjModel* m = s.model.get();
  mjData* d = s.data.get();
  std::vector<int> ids;
  std::string why;
  REQUIRE(ResolveObjects(m, library, &ids, &why));
  BindResidual(m, library, ids);
  const std::vector<double> parameters = library.DefaultParameters();
  std::copy(parameters.begin(), parameters.end(), d->userdata + kUserdataParameters);
  const int nq = m->nq, nv = m->nv, nu = m->nu, ns = m->nsensordata, ndx = 2 * nv;

  const auto [pose, name] = GENERATE(table<Pose, const char*>(
      {{Pose::kStanding, "standing"}, {Pose::kSingleSupport, "single support"}, {Pose::kLying, "lying"}}));
  const double h = GENERATE(0.01, 0.03);
  // A trace of fluid drag (forces mjd_smooth_vel and the contact laws do not cover) sends the velocity and
  // control columns through perturbed forward passes instead of the nominal's analytic derivatives.
  const bool drag = GENERATE(false, true);
  INFO(name << ", step " << h << " s" << (drag ? ", with fluid drag" : ""));
  m->opt.timestep = h;
  m->opt.viscosity = drag ? 1e-6 : 0;
  CHECK(SmoothDerivativesAnalytic(m) == !drag);
  // The cost the behaviors plan in from such a state (its residual rows are the sensors differenced).
  d->userdata[kUserdataCostIndex] = library.CostIndex(pose == Pose::kLying ? "lying" : pose == Pose::kStanding ? "stand" : "l_stance");
  Place(m, pose, d);
  const std::vector<double> qpos(d->qpos, d->qpos + nq), qvel(d->qvel, d->qvel + nv), ctrl(d->ctrl, d->ctrl + nu);
  mj_forward(m, d);
  int near = 0;
  std::vector<double> scratch(nv, 0.0);
  near = AddSmoothContactForces(m, d, scratch.data());
  INFO(near << " contact spheres near the ground");
  CHECK(near >= (pose == Pose::kSingleSupport ? 4 : 8));

  std::vector<double> A(ndx * ndx), B(ndx * nu), C(ns * ndx), D(ns * nu);
  PlanningTransitionDerivatives(m, d, 1e-6, false, A.data(), B.data(), C.data(), D.data());
  // d is left at the nominal state.
  CHECK(std::equal(qpos.begin(), qpos.end(), d->qpos));
  CHECK(std::equal(qvel.begin(), qvel.end(), d->qvel));

  // The plain yardstick: the whole step (every stage, the implicit system formed and factored anew) from the
  // perturbed tangent state and controls, its next state as a tangent offset from a fixed reference.
  PlanningStep(m, d);
  const std::vector<double> reference(d->qpos, d->qpos + nq);
  auto step = [&](const std::vector<double>& x) {
    mju_copy(d->qpos, qpos.data(), nq);
    mj_integratePos(m, d->qpos, x.data(), 1);
    for (int k = 0; k < nv; k++) d->qvel[k] = qvel[k] + x[nv + k];
    for (int k = 0; k < nu; k++) d->ctrl[k] = ctrl[k] + x[ndx + k];
    d->time = 0;
    PlanningStep(m, d);
    std::vector<double> out(ndx + ns);
    mj_differentiatePos(m, out.data(), 1, reference.data(), d->qpos);
    std::copy(d->qvel, d->qvel + nv, out.begin() + nv);
    // The sensors of the step are those of its forward pass, before the integration.
    std::copy(d->sensordata, d->sensordata + ns, out.begin() + ndx);
    return out;
  };
  const std::vector<double> J = test::CentralJacobian(step, std::vector<double>(ndx + nu, 0.0), 1e-6);
  std::vector<double> Ac(ndx * ndx), Bc(ndx * nu), Cc(ns * ndx), Dc(ns * nu);
  for (int r = 0; r < ndx + ns; r++) {
    for (int c = 0; c < ndx + nu; c++) {
      const double v = J[r * (ndx + nu) + c];
      if (r < ndx && c < ndx) Ac[r * ndx + c] = v;
      if (r < ndx && c >= ndx) Bc[r * nu + c - ndx] = v;
      if (r >= ndx && c < ndx) Cc[(r - ndx) * ndx + c] = v;
      if (r >= ndx && c >= ndx) Dc[(r - ndx) * nu + c - ndx] = v;
    }
  }
  INFO("max |A| " << MaxAbs(Ac) << ", |B| " << MaxAbs(Bc) << ", |C| " << MaxAbs(Cc) << ", |D| " << MaxAbs(Dc));
  CHECK(MaxAbs(Cc) > 0);  // the residual is bound: its rows are differenced too
  CHECK(RelativeError(A, Ac) < 2e-3);
  CHECK(RelativeError(B, Bc) < 2e-3);  // closed form
  // A residual with a kink inside the perturbation (a term that switches there, as some get-up terms do
  // lying) differences to 1/eps in both; those rows are not the dynamics' and are left out, a few at most.
  int kinked = 0;
  for (int r = 0; r < ns; r++) {
    double largest = 0;
    for (int c = 0; c < ndx; c++) largest = std::max(largest, std::fabs(Cc[r * ndx + c]));
    if (largest < 1e4) continue;
    kinked++;
    std::fill(C.begin() + r * ndx, C.begin() + (r + 1) * ndx, 0.0);
    std::fill(Cc.begin() + r * ndx, Cc.begin() + (r + 1) * ndx, 0.0);
  }
  CHECK(kinked <= 2);
  CHECK(RelativeError(C, Cc) < 2e-3);
  CHECK(RelativeError(D, Dc) < 2e-3);
  UnbindResidual(m);
}

TEST_CASE("smooth contacts: the implicit step stays stable where explicit Euler blows up", "[smooth_contact]") {
  // Dropped from standing with the motors off, at the planner's substeps: the robot falls, but no
  // velocity grows beyond what a fall gives, and the soles end above the ground by less than their sinking.
  const BehaviorLibrary& library = test::CompiledLibrary("humanoid");
  SmoothModel s = LoadSmoothHumanoid(library);
  mjModel* m = s.model.get();
  mjData* d = s.data.get();
  const double h = GENERATE(0.005, 0.01, 0.02);
  INFO("step " << h << " s");
  m->opt.timestep = h;
  Place(m, Pose::kStanding, d);
  mju_zero(d->ctrl, m->nu);
  double fastest = 0;
  for (int i = 0; i < static_cast<int>(2 / h); i++) {
    PlanningStep(m, d);
    for (int k = 0; k < m->nv; k++) fastest = std::max(fastest, std::fabs(d->qvel[k]));
  }
  // Measured: 11 rad/s at 1.25-5 ms (the converged fall), 38 and 24 at 10 and 20 ms; explicit Euler reaches
  // 1e4-1e8. Gravity, the joint springs and the contact points' motion stay explicit, so a fall at long steps
  // is stable but not accurate.
  CHECK(fastest < 60);
  const int foot = mj_name2id(m, mjOBJ_BODY, "right_foot");
  CHECK(d->xpos[3 * foot + 2] > -0.03);
}

TEST_CASE("smooth contacts: the ground pushes the robot up with the declared spring and never pulls",
          "[smooth_contact]") {
  const BehaviorLibrary& library = test::CompiledLibrary("humanoid");
  SmoothModel s = LoadSmoothHumanoid(library);
  mjModel* m = s.model.get();
  mjData* d = s.data.get();
  SmoothContactParameters p;
  const std::vector<ContactSphere> spheres = CarriedContactSpheres(m, &p);
  REQUIRE(spheres.size() == 35);  // 16 capsules and 3 spheres
  Place(m, Pose::kStanding, d);
  mju_zero(d->qvel, m->nv);
  // The root's vertical force from the contacts alone equals the sum of the springs k s sp(d / s).
  mj_kinematics(m, d);
  mj_comPos(m, d);
  std::vector<double> qfrc(m->nv, 0.0);
  AddSmoothContactForces(m, d, qfrc.data());
  double expected = 0;
  for (const ContactSphere& c : spheres) {
    const double* xmat = d->xmat + 9 * c.body;
    const double z = d->xpos[3 * c.body + 2] + xmat[6] * c.pos[0] + xmat[7] * c.pos[1] + xmat[8] * c.pos[2];
    const double depth = c.radius - (z - p.ground_height);
    expected += p.stiffness * p.smoothing * std::log1p(std::exp(depth / p.smoothing));
  }
  // Spheres beyond the cutoff add less than 1e-5 k s each.
  CHECK(qfrc[2] == Approx(expected).margin(1e-4 * p.stiffness * p.smoothing * spheres.size()));
  // Pulling the robot up fast: the ground lets go (the normal force stays positive, and small).
  for (int k = 0; k < m->nv; k++) d->qvel[k] = 0;
  d->qvel[2] = 2;  // 2 m/s upwards
  mj_fwdVelocity(m, d);
  std::fill(qfrc.begin(), qfrc.end(), 0.0);
  AddSmoothContactForces(m, d, qfrc.data());
  CHECK(qfrc[2] >= 0);
  CHECK(qfrc[2] < 0.01 * expected);
}

TEST_CASE("robot descriptions: the built-in ones check, bad ones get their place and the valid choices",
          "[smooth_contact]") {
  INFO(BuiltinRobotErrors());
  CHECK(BuiltinRobotErrors().empty());
  const RobotDescription* humanoid = FindRobotDescription("humanoid/humanoid.xml");
  REQUIRE(humanoid);
  CHECK(humanoid->smooth.geoms.size() == 19);

  auto errors = [](const std::string& text) {
    compiler::Diagnostics diagnostics;
    RobotDescription r;
    const bool ok = compiler::ParseRobotDescription("robot.yaml", text, &diagnostics, &r);
    CHECK(ok == !diagnostics.HasErrors());
    return diagnostics.FormatText();
  };
  const std::string limits = "  joint_limits: {stiffness: 100, dissipation: 1, smoothing: 0.02}\n";
  const std::string good = "model: humanoid/humanoid.xml\nplanning_contacts: smooth\nsmooth_contacts:\n"
                           "  geoms: [right_hand]\n  stiffness: 3000\n  dissipation: 5\n  smoothing: 0.005\n"
                           "  friction: 1\n  slip_speed: 0.1\n" + limits;
  CHECK(errors(good).empty());
  CHECK_THAT(errors("model: humanoid/humanoid.xml\nplanning_contacts: soft\n"),
             Catch::Contains("robot.yaml:2:20: error: planning_contacts: unknown 'soft'"));
  CHECK_THAT(errors("model: humanoid/humanoid.xml\nplanning_contacts: smooth\n"),
             Catch::Contains("planning_contacts: smooth needs a smooth_contacts section"));
  std::string bad = good;
  bad.replace(bad.find("right_hand"), 10, "right_hnd");
  CHECK_THAT(errors(bad), Catch::Contains("robot.yaml:4:11: error: geoms: the model has no geom 'right_hnd' "
                                          "(did you mean 'right_hand'?)"));
  bad = good;
  bad.replace(bad.find("stiffness: 3000"), 15, "stiffness: -1");
  CHECK_THAT(errors(bad), Catch::Contains("stiffness: expected a number in (0, 1e+07], found -1"));
  bad = good;
  bad.replace(bad.find("  friction: 1\n"), 14, "");
  CHECK_THAT(errors(bad), Catch::Contains("friction"));
  CHECK_THAT(errors(good + "  stiffnes: 3\n"), Catch::Contains("stiffnes"));
  CHECK_THAT(errors("model: nowhere.xml\n"), Catch::Contains("robot.yaml:1:8: error:"));
}

TEST_CASE("planning contacts: MuJoCo's by default, smooth on request, refused for a robot without them",
          "[smooth_contact]") {
  const BehaviorLibrary& library = test::CompiledLibrary("humanoid");
  std::string error;
  PlanningModelOptions options;
  REQUIRE(ResolvePlanningContacts(library, std::nullopt, &options, &error));
  CHECK(options.contacts == PlanningContacts::kMujoco);
  REQUIRE(ResolvePlanningContacts(library, PlanningContacts::kSmooth, &options, &error));
  CHECK(options.contacts == PlanningContacts::kSmooth);
  CHECK(options.smooth.geoms.size() == 19);
  BehaviorLibrary other = test::PendulumLibrary();
  CHECK_FALSE(ResolvePlanningContacts(other, PlanningContacts::kSmooth, &options, &error));
  CHECK_THAT(error, Catch::Contains("has no smooth planning contacts"));
  // A MuJoCo-contact planning model steps as mj_step does.
  UniqueModel m = test::LibraryPlanningModel(library);
  CHECK_FALSE(CarriesSmoothContacts(m.get()));
  UniqueData a(mj_makeData(m.get())), b(mj_makeData(m.get()));
  Place(m.get(), Pose::kStanding, a.get());
  Place(m.get(), Pose::kStanding, b.get());
  PlanningStep(m.get(), a.get());
  mj_step(m.get(), b.get());
  CHECK(std::equal(a->qpos, a->qpos + m->nq, b->qpos));
}

}  // namespace
}  // namespace hmpc
