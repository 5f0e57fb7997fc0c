// The generated code computes what the expressions say: a spec that uses every quantity and operation is
// compiled into a shared library (with -Wall -Wextra -Werror), loaded as `hmpc run --behaviors` loads one, and
// its residuals, conditions and alterations are compared with the same quantities computed here from mjData.
#include <mujoco/mujoco.h>

#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "compiler/behavior_compiler.h"
#include "compiler/code_generator.h"
#include "compiler/shared_library_builder.h"
#include "runtime/cost/behavior_loader.h"
#include "runtime/cost/generated_support.h"
#include "runtime/cost/residual_sensor.h"
#include "runtime/cost/transition_condition.h"
#include "runtime/model/robot_models.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

const char* const kArmXml = R"(
<mujoco model="arm">
  <worldbody>
    <body name="target" mocap="true" pos="1 0 1">
      <geom type="sphere" size="0.05" contype="0" conaffinity="0"/>
    </body>
    <body name="arm" pos="0 0 1">
      <joint name="shoulder" type="ball" damping="0.1"/>
      <geom name="upper" type="capsule" fromto="0 0 0 0.5 0 0" size="0.05"/>
      <body name="forearm" pos="0.5 0 0">
        <joint name="elbow" type="hinge" axis="0 1 0" damping="0.1"/>
        <geom type="capsule" fromto="0 0 0 0.4 0 0" size="0.04"/>
        <site name="tip" pos="0.4 0 0"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="elbow_motor" joint="elbow" gear="2"/>
  </actuator>
  <sensor>
    <framepos name="tip_pos" objtype="site" objname="tip"/>
  </sensor>
</mujoco>
)";

// Each term's residual is one of the language's quantities or operations.
const char* const kArmSpec = R"(robot: arm.xml
default_cost: main
parameters:
  goal: {value: [0.5, 0.2, 1.1], type: position, unit: m}
  gain: 3
residuals:
  tip: pos(tip)
classes:
  main:
    terms:
      site_pos: {residual: tip, norm: quadratic, weight: 1}
      body_mat: {residual: mat(forearm), norm: quadratic, weight: 1}
      axis: {residual: axis_y(forearm), norm: quadratic, weight: 1}
      heading: {residual: heading(forearm), norm: quadratic, weight: 1}
      site_linvel: {residual: linvel(site:tip), norm: quadratic, weight: 1}
      body_angvel: {residual: angvel(forearm), norm: quadratic, weight: 1}
      body_linacc: {residual: linacc(forearm), norm: quadratic, weight: 1}
      body_angacc: {residual: angacc(forearm), norm: quadratic, weight: 1}
      subtree: {residual: "[subtree_com(arm), com, subtree_linvel(arm)]", norm: quadratic, weight: 1}
      joints: {residual: "[qpos(shoulder), qvel(shoulder), qpos(elbow), qvel(elbow)]", norm: quadratic, weight: 1}
      controls: {residual: "[ctrl(elbow_motor), ctrl, act_free]", norm: quadratic, weight: 1}
      sensor: {residual: sensor(tip_pos), norm: quadratic, weight: 1}
      parameters: {residual: "goal * gain - [1, 1, 1]", norm: quadratic, weight: 1}
      selection: {residual: "[qpos[4], qvel.zx, qpos[1:3]]", norm: quadratic, weight: 1}
      matrix: {residual: "[mat(forearm) * [1, 0, 0], transpose(mat(forearm)) * tip]", norm: quadratic, weight: 1}
      matrix_product: {residual: mat(arm) * mat(forearm), norm: quadratic, weight: 1}
      products: {residual: "[dot(tip, pos(forearm)), norm(tip), cross(tip, axis_z(arm)), normalize(tip)]", norm: quadratic, weight: 1}
      elementwise: {residual: "[abs(-tip), sqrt(abs(tip)), sin(time), cos(time), atan2(tip.y, tip.x)]", norm: quadratic, weight: 1}
      limits: {residual: "[min(tip, 0.5), max(tip, 0.5), clamp(tip, -0.1, 0.2)]", norm: quadratic, weight: 1}
      segments: {residual: "[segment_offset(tip, pos(arm), pos(target)), segment_offset_xy(tip, pos(arm), pos(target))]", norm: quadratic, weight: 1}
      arithmetic: {residual: "[tip / [2, 4, 8], tip / 2, 2 - tip, -(tip + 1) * tip]", norm: quadratic, weight: 1}
      constants: {residual: "[gravity, time_in_cost * 3, pi]", norm: quadratic, weight: 1}
      geom: {residual: pos(geom:upper), norm: quadratic, weight: 1}
    transitions:
      - name: reached
        to: other
        when: {residual: tip - goal, norm: l2, below: 0.3}
        after: 0.2
        alter:
          goal: tip + [0, 0, 0.1]
          mocap_pos(target): goal
          mocap_quat(target): "[0, 0, 0, 1]"
      - name: spin
        to: other
        when: {residual: "[qvel(elbow), 2 * qvel(elbow)]", norm: max_abs, above: 1}
  other:
    extends: main
    remove: [site_pos]
    remove_transitions: [reached, spin]
)";

std::string Directory(const std::string& path) { return path.substr(0, path.find_last_of('/')); }

struct ArmFixture {
  ArmFixture() {
    model_path = test::WriteTemporaryModel("arm.xml", kArmXml);
    REQUIRE(!model_path.empty());
    spec_path = Directory(model_path) + "/arm_behavior.yaml";
    std::ofstream(spec_path) << kArmSpec;
  }
  std::string model_path, spec_path;
};

}  // namespace

TEST_CASE("generated code computes every quantity and operation of the language", "[compiler][codegen]") {
  ArmFixture fixture;
  // 'act_free' is not a name of the language: first see the error, then fix the spec as a user would.
  compiler::Diagnostics first;
  compiler::CompiledBehavior behavior;
  REQUIRE_FALSE(compiler::CompileBehaviorFile(fixture.spec_path, &first, &behavior));
  INFO(first.FormatText());
  CHECK(first.FormatText().find("unknown name 'act_free'") != std::string::npos);
  std::string spec = kArmSpec;
  spec.replace(spec.find(", act_free"), 10, "");
  std::ofstream(fixture.spec_path) << spec;

  compiler::Diagnostics diagnostics;
  const bool compiled = compiler::CompileBehaviorFile(fixture.spec_path, &diagnostics, &behavior);
  INFO(diagnostics.FormatText());
  REQUIRE(compiled);
  const std::string library_path = Directory(fixture.model_path) + "/arm_behavior.so";
  std::string error;
  // BuildSharedLibrary compiles with -Wall -Wextra -Werror: a warning in generated code fails here.
  REQUIRE(compiler::BuildSharedLibrary(compiler::DefaultToolchain(), compiler::GenerateBehaviorSource(behavior),
                                       library_path, &error));
  INFO(error);
  std::unique_ptr<LoadedBehaviorLibrary> loaded = LoadedBehaviorLibrary::Open(library_path, &error);
  REQUIRE(loaded);
  const BehaviorLibrary& library = loaded->library();
  CHECK(library.name == "arm_behavior");
  CHECK(library.content_hash == behavior.content_hash);

  UniqueModel m = LoadPlanningModel(fixture.model_path, library, PlanningModelOptions(), &error);
  REQUIRE(m);
  std::vector<int> ids;
  REQUIRE(ResolveObjects(m.get(), library, &ids, &error));
  BindResidual(m.get(), library, ids);
  UniqueData d(mj_makeData(m.get()));
  // A posture with every joint bent and moving, a control, a time.
  const double quat[4] = {0.9, 0.1, -0.3, 0.2};
  mju_copy(d->qpos, quat, 4);
  mju_normalize4(d->qpos);
  d->qpos[4] = 0.7;
  const double qvel[4] = {0.3, -0.5, 0.8, 1.2};
  mju_copy(d->qvel, qvel, 4);
  d->ctrl[0] = 0.4;
  d->time = 0.37;
  const int cost = library.CostIndex("main");
  d->userdata[kUserdataCostIndex] = cost;
  d->userdata[kUserdataTimeInCost] = 0.25;
  const std::vector<double> parameters = library.DefaultParameters();
  mju_copy(d->userdata + kUserdataParameters, parameters.data(), library.parameter_dim);
  mj_forward(m.get(), d.get());
  const double* r = d->sensordata + ResidualAddress(m.get());

  std::map<std::string, std::vector<double>> got;
  for (const TermDefinition& t : library.costs[cost].terms) {
    got[t.name] = std::vector<double>(r + t.residual_offset, r + t.residual_offset + t.dim);
  }
  // The same quantities, computed here.
  auto body = [&](const char* name) { return mj_name2id(m.get(), mjOBJ_BODY, name); };
  const int forearm = body("forearm"), arm = body("arm"), target = body("target");
  const int tip_site = mj_name2id(m.get(), mjOBJ_SITE, "tip");
  const double* tip = d->site_xpos + 3 * tip_site;
  const double* R = d->xmat + 9 * forearm;
  std::map<std::string, std::vector<double>> want;
  want["site_pos"] = {tip[0], tip[1], tip[2]};
  want["body_mat"] = std::vector<double>(R, R + 9);
  want["axis"] = {R[1], R[4], R[7]};
  const double h = std::hypot(R[0], R[3]);
  want["heading"] = {R[0] / h, R[3] / h, 0};
  double v[6];
  mj_objectVelocity(m.get(), d.get(), mjOBJ_SITE, tip_site, v, 0);
  want["site_linvel"] = {v[3], v[4], v[5]};
  mj_objectVelocity(m.get(), d.get(), mjOBJ_BODY, forearm, v, 0);
  want["body_angvel"] = {v[0], v[1], v[2]};
  mj_rnePostConstraint(m.get(), d.get());
  mj_objectAcceleration(m.get(), d.get(), mjOBJ_BODY, forearm, v, 0);
  want["body_linacc"] = {v[3], v[4], v[5] - 9.81};
  want["body_angacc"] = {v[0], v[1], v[2]};
  mj_subtreeVel(m.get(), d.get());
  const double* sc = d->subtree_com + 3 * arm;
  const double* world = d->subtree_com;
  const double* sv = d->subtree_linvel + 3 * arm;
  want["subtree"] = {sc[0], sc[1], sc[2], world[0], world[1], world[2], sv[0], sv[1], sv[2]};
  want["joints"] = {d->qpos[0], d->qpos[1], d->qpos[2], d->qpos[3], d->qvel[0], d->qvel[1], d->qvel[2], d->qpos[4], d->qvel[3]};
  want["controls"] = {0.4, 0.4};
  want["sensor"] = {tip[0], tip[1], tip[2]};
  want["parameters"] = {0.5 * 3 - 1, 0.2 * 3 - 1, 1.1 * 3 - 1};
  want["selection"] = {d->qpos[4], d->qvel[2], d->qvel[0], d->qpos[1], d->qpos[2]};
  double rt[3];
  mju_mulMatTVec(rt, R, tip, 3, 3);
  want["matrix"] = {R[0], R[3], R[6], rt[0], rt[1], rt[2]};
  double mm[9];
  mju_mulMatMat(mm, d->xmat + 9 * arm, R, 3, 3, 3);
  want["matrix_product"] = std::vector<double>(mm, mm + 9);
  const double* fa = d->xpos + 3 * forearm;
  const double* za = d->xmat + 9 * arm;
  const double z[3] = {za[2], za[5], za[8]};
  double c[3];
  mju_cross(c, tip, z);
  const double n = mju_norm3(tip);
  want["products"] = {mju_dot3(tip, fa), n, c[0], c[1], c[2], tip[0] / n, tip[1] / n, tip[2] / n};
  want["elementwise"] = {std::fabs(tip[0]), std::fabs(tip[1]), std::fabs(tip[2]), std::sqrt(std::fabs(tip[0])),
                         std::sqrt(std::fabs(tip[1])), std::sqrt(std::fabs(tip[2])), std::sin(0.37), std::cos(0.37),
                         std::atan2(tip[1], tip[0])};
  std::vector<double> limits;
  for (int k = 0; k < 3; k++) limits.push_back(std::fmin(tip[k], 0.5));
  for (int k = 0; k < 3; k++) limits.push_back(std::fmax(tip[k], 0.5));
  for (int k = 0; k < 3; k++) limits.push_back(std::fmin(std::fmax(tip[k], -0.1), 0.2));
  want["limits"] = limits;
  // Closest point of the segment from the arm's origin to the target, in space and in the ground plane.
  const double* a = d->xpos + 3 * arm;
  const double* b = d->xpos + 3 * target;
  auto closest = [&](int dims) {
    double ab2 = 0, apab = 0;
    for (int k = 0; k < dims; k++) {
      ab2 += (b[k] - a[k]) * (b[k] - a[k]);
      apab += (tip[k] - a[k]) * (b[k] - a[k]);
    }
    const double t = std::fmin(std::fmax(apab / ab2, 0.0), 1.0);
    std::vector<double> out;
    for (int k = 0; k < dims; k++) out.push_back(tip[k] - a[k] - t * (b[k] - a[k]));
    return out;
  };
  std::vector<double> segments = closest(3);
  for (double x : closest(2)) segments.push_back(x);
  want["segments"] = segments;
  std::vector<double> arithmetic;
  for (int k = 0; k < 3; k++) arithmetic.push_back(tip[k] / (k == 0 ? 2 : k == 1 ? 4 : 8));
  for (int k = 0; k < 3; k++) arithmetic.push_back(tip[k] / 2);
  for (int k = 0; k < 3; k++) arithmetic.push_back(2 - tip[k]);
  for (int k = 0; k < 3; k++) arithmetic.push_back(-(tip[k] + 1) * tip[k]);
  want["arithmetic"] = arithmetic;
  want["constants"] = {0, 0, -9.81, 0.75, M_PI};
  const double* upper = d->geom_xpos + 3 * mj_name2id(m.get(), mjOBJ_GEOM, "upper");
  want["geom"] = {upper[0], upper[1], upper[2]};

  REQUIRE(got.size() == want.size());
  for (const auto& [name, values] : want) {
    INFO("term " << name);
    REQUIRE(got[name].size() == values.size());
    for (size_t i = 0; i < values.size(); i++) CHECK(got[name][i] == Approx(values[i]).margin(1e-12));
  }

  // A cost that does not use a slot leaves it zero.
  const int other = library.CostIndex("other");
  d->userdata[kUserdataCostIndex] = other;
  mj_forward(m.get(), d.get());
  for (const TermDefinition& t : library.costs[cost].terms) {
    if (t.name == "site_pos") {
      for (int i = 0; i < t.dim; i++) CHECK(r[t.residual_offset + i] == 0);
    }
  }

  // Conditions: the first transition's residual is tip - goal, the second's [qvel(elbow), 2 qvel(elbow)].
  const std::vector<TransitionDefinition>& transitions = library.costs[cost].transitions;
  REQUIRE(transitions.size() == 2);
  CHECK(transitions[0].name == "reached");
  CHECK(transitions[1].name == "spin");
  CHECK(library.costs[other].transitions.empty());  // removed by name below
  REQUIRE(library.max_condition_dim == 3);
  ResidualContext context;
  context.cost_index = cost;
  context.time_in_cost = 0.25;
  context.parameters = parameters.data();
  context.ids = ids.data();
  double condition[3];
  library.condition(m.get(), d.get(), context, transitions[0].index, condition);
  for (int k = 0; k < 3; k++) CHECK(condition[k] == Approx(tip[k] - parameters[k]).margin(1e-12));
  const double distance = std::sqrt(std::pow(tip[0] - 0.5, 2) + std::pow(tip[1] - 0.2, 2) + std::pow(tip[2] - 1.1, 2));
  CHECK(ConditionMeasureValue(transitions[0], condition) == Approx(distance).margin(1e-12));
  CHECK(TransitionFires(transitions[0], distance, 0.25) == (distance < 0.3));
  CHECK_FALSE(TransitionFires(transitions[0], 0.0, 0.1));  // before its dwell time
  library.condition(m.get(), d.get(), context, transitions[1].index, condition);
  CHECK(condition[0] == Approx(1.2).margin(1e-12));
  CHECK(condition[1] == Approx(2.4).margin(1e-12));
  CHECK(ConditionMeasureValue(transitions[1], condition) == Approx(2.4).margin(1e-12));
  CHECK(TransitionFires(transitions[1], 2.4, 0));

  // Alterations are simultaneous: the mocap target gets the goal as it was before the goal moved.
  std::vector<double> altered = parameters;
  library.alteration(m.get(), d.get(), context, transitions[0].index, altered.data());
  CHECK(altered[0] == Approx(tip[0]).margin(1e-12));
  CHECK(altered[1] == Approx(tip[1]).margin(1e-12));
  CHECK(altered[2] == Approx(tip[2] + 0.1).margin(1e-12));
  CHECK(altered[3] == parameters[3]);
  const int mocap = m->body_mocapid[target];
  CHECK(d->mocap_pos[3 * mocap + 0] == 0.5);
  CHECK(d->mocap_pos[3 * mocap + 1] == 0.2);
  CHECK(d->mocap_pos[3 * mocap + 2] == 1.1);
  CHECK(d->mocap_quat[4 * mocap + 3] == 1);
  CHECK(transitions[0].alterations.size() == 3);
  CHECK(transitions[0].alterations[1].target == "mocap_pos(target)");
  UnbindResidual(m.get());
}

TEST_CASE("a behavior compiled to a shared library equals the compiled-in one", "[compiler][codegen]") {
  // Bit for bit: `hmpc compile` builds with the code-generation flags of the built-in behaviors (where the
  // compiler fuses multiply-adds depends on them, and a run with other last bits is another run).
  const std::string dir = Directory(test::WriteTemporaryModel("unused.xml", ""));
  std::string error;
  for (const std::string name : {"stand", "humanoid"}) {
    INFO(name);
    const BehaviorLibrary& builtin = test::CompiledLibrary(name);
    compiler::Diagnostics diagnostics;
    compiler::CompiledBehavior behavior;
    REQUIRE(compiler::CompileBehaviorFile(HMPC_SOURCE_DIR "/behaviors/" + name + ".yaml", &diagnostics, &behavior));
    CHECK(behavior.content_hash == builtin.content_hash);
    const std::string path = dir + "/" + name + ".so";
    REQUIRE(compiler::BuildSharedLibrary(compiler::DefaultToolchain(), compiler::GenerateBehaviorSource(behavior),
                                         path, &error));
    std::unique_ptr<LoadedBehaviorLibrary> loaded = LoadedBehaviorLibrary::Open(path, &error);
    INFO(error);
    REQUIRE(loaded);
    const BehaviorLibrary& shared = loaded->library();
    CHECK(&shared != &builtin);
    CHECK(shared.residual != builtin.residual);
    REQUIRE(shared.residual_dim == builtin.residual_dim);
    REQUIRE(shared.costs.size() == builtin.costs.size());
    for (size_t c = 0; c < builtin.costs.size(); c++) CHECK(shared.costs[c].max_substep == builtin.costs[c].max_substep);
    if (name == std::string("humanoid")) {
      // `upright` asks its costs planned in 10 ms substeps; the get-up's poses on the ground keep the planner's.
      CHECK(builtin.costs[builtin.CostIndex("stand")].max_substep == 0.01);
      CHECK(builtin.costs[builtin.CostIndex("left_step")].max_substep == 0.01);
      CHECK(builtin.costs[builtin.CostIndex("crouch")].max_substep == 0);
    }

    UniqueModel m1 = test::LibraryPlanningModel(builtin);
    UniqueModel m2 = test::LibraryPlanningModel(shared);
    std::vector<int> ids;
    REQUIRE(ResolveObjects(m1.get(), builtin, &ids, &error));
    BindResidual(m1.get(), builtin, ids);
    BindResidual(m2.get(), shared, ids);
    UniqueData d1(mj_makeData(m1.get())), d2(mj_makeData(m2.get()));
    const std::vector<double> parameters = builtin.DefaultParameters();
    // Postures, speeds and controls drawn from a seeded generator, the same for both libraries.
    std::mt19937 random(7);
    std::uniform_real_distribution<double> unit(-1, 1);
    int differing = 0;
    for (int sample = 0; sample < 200; sample++) {
      d1->qpos[2] = 1.2 + 0.1 * unit(random);
      for (int j = 7; j < m1->nq; j++) d1->qpos[j] = 0.5 * unit(random);
      for (int j = 0; j < m1->nv; j++) d1->qvel[j] = unit(random);
      for (int j = 0; j < m1->nu; j++) d1->ctrl[j] = unit(random);
      d1->time = 0.37;
      d1->userdata[kUserdataTimeInCost] = 0.5 + 0.5 * unit(random);
      mju_copy(d1->userdata + kUserdataParameters, parameters.data(), builtin.parameter_dim);
      mju_copy(d2->qpos, d1->qpos, m1->nq);
      mju_copy(d2->qvel, d1->qvel, m1->nv);
      mju_copy(d2->ctrl, d1->ctrl, m1->nu);
      d2->time = d1->time;
      mju_copy(d2->userdata, d1->userdata, m1->nuserdata);
      mj_forward(m1.get(), d1.get());
      mj_forward(m2.get(), d2.get());
      const double* r1 = d1->sensordata + ResidualAddress(m1.get());
      const double* r2 = d2->sensordata + ResidualAddress(m2.get());
      for (int i = 0; i < builtin.residual_dim; i++) differing += r1[i] != r2[i];
    }
    CHECK(differing == 0);
    UnbindResidual(m1.get());
    UnbindResidual(m2.get());
  }

  // What is not a behavior library is refused with the reason.
  CHECK_FALSE(LoadedBehaviorLibrary::Open(dir + "/missing.so", &error));
  CHECK(error.find("cannot load behavior library") != std::string::npos);
}

}  // namespace hmpc

namespace hmpc {

TEST_CASE("generated subtree velocities equal mj_subtreeVel's bit for bit", "[compiler][codegen]") {
  // The same MuJoCo calls in the same order: a residual reads the same numbers as before the helper replaced
  // mj_subtreeVel, so closed-loop runs stay the same run for run.
  UniqueModel m = test::LibraryPlanningModel(test::CompiledLibrary("humanoid"));
  UniqueData d(mj_makeData(m.get()));
  std::mt19937 random(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 50; trial++) {
    mj_resetData(m.get(), d.get());
    d->qpos[2] = 1.3;
    for (int i = 7; i < m->nq; i++) d->qpos[i] += 0.3 * normal(random);
    for (int i = 0; i < m->nv; i++) d->qvel[i] = normal(random);
    mj_forward(m.get(), d.get());
    mj_subtreeVel(m.get(), d.get());
    for (int body = 0; body < m->nbody; body++) {
      double linvel[3];
      generated::SubtreeLinvel(m.get(), d.get(), body, linvel);
      INFO("trial " << trial << " body " << body);
      for (int k = 0; k < 3; k++) CHECK(linvel[k] == d->subtree_linvel[3 * body + k]);
    }
  }
}

}  // namespace hmpc
