// Benchmark (not a test; run `build/bin/hmpc_bench`): the generated standing residual
// against the hand-written one, per evaluation, on the same states. Figures go to BENCHMARKS.md.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include <catch2/catch.hpp>

#include "runtime/cost/residual_sensor.h"
#include "runtime/model/robot_models.h"
#include "runtime/util/statistics.h"
#include "test/fixtures/reference/reference_stand_cost.h"
#include "test/fixtures/test_models.h"

namespace hmpc {

TEST_CASE("benchmark: generated against hand-written standing residual", "[benchmark]") {
  const BehaviorLibrary& generated = test::CompiledLibrary("stand");
  const BehaviorLibrary& reference = test::ReferenceStandLibrary();
  UniqueModel m = test::LibraryPlanningModel(generated);
  std::string error;
  UniqueData d(mj_makeData(m.get()));
  d->qpos[2] = 1.25;
  for (int j = 7; j < m->nq; j++) d->qpos[j] = 0.1 * std::sin(j);
  for (int j = 0; j < m->nv; j++) d->qvel[j] = 0.3 * std::cos(j);
  mj_forward(m.get(), d.get());  // no residual bound: the sensor stays zero, the kinematics are ready

  std::vector<int> generated_ids, reference_ids;
  REQUIRE(ResolveObjects(m.get(), generated, &generated_ids, &error));
  REQUIRE(ResolveObjects(m.get(), reference, &reference_ids, &error));
  const double parameters[1] = {1.25};
  std::vector<double> r(generated.residual_dim);
  auto time_per_call = [&](const BehaviorLibrary& library, const std::vector<int>& ids) {
    ResidualContext context;
    context.parameters = parameters;
    context.ids = ids.data();
    constexpr int kCalls = 20000;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < kCalls; i++) library.residual(m.get(), d.get(), context, r.data());
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count() / kCalls;
  };
  std::vector<double> gen_us, ref_us, ratio;
  for (int round = 0; round < 61; round++) {  // alternating, so machine noise falls on both alike
    gen_us.push_back(time_per_call(generated, generated_ids));
    ref_us.push_back(time_per_call(reference, reference_ids));
    ratio.push_back(gen_us.back() / ref_us.back());
  }
  std::printf("residual evaluation (us per call, 61 rounds of 20000): generated median %.3f (p10 %.3f, p90 %.3f), "
              "hand-written median %.3f (p10 %.3f, p90 %.3f); per-round ratio median %.3f (p10 %.3f, p90 %.3f)\n",
              Median(gen_us), Quantile(gen_us, 0.1), Quantile(gen_us, 0.9), Median(ref_us), Quantile(ref_us, 0.1),
              Quantile(ref_us, 0.9), Median(ratio), Quantile(ratio, 0.1), Quantile(ratio, 0.9));
  // The target (BENCHMARKS.md): generated code as fast as hand-written, within the rounds' noise.
  constexpr double kParity = 1.05;
  CHECK(Median(ratio) <= kParity);
}

}  // namespace hmpc
