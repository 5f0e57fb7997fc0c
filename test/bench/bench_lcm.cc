// Benchmark (not a test; run `build/bin/hmpc_bench`): the policy message of the standing
// humanoid (16 knots): its size, encode and decode times, the controller's check and hand-over, and one control
// tick. Figures go to BENCHMARKS.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include <catch2/catch.hpp>

#include "hmpc/lcmt_policy.hpp"
#include "runtime/control/policy_controller.h"
#include "runtime/lcm/policy_message.h"
#include "runtime/model/model_search_path.h"
#include "runtime/model/robot_models.h"
#include "runtime/util/statistics.h"

namespace hmpc {

TEST_CASE("benchmark: policy message and control tick", "[benchmark]") {
  std::string path, error;
  REQUIRE(ResolveModelPath(kDefaultRobotModel, &path, &error));
  UniqueModel m = LoadSimulationModel(path, SimulationModelOptions(), &error);
  REQUIRE(m);
  LinearFeedbackPolicy policy;
  policy.Allocate(m.get(), 16);
  for (int k = 0; k < 16; k++) {
    policy.time[k] = 0.03 * k;
    policy.qpos[k * m->nq + 2] = 1.25;
    policy.qpos[k * m->nq + 3] = 1;
  }
  for (size_t i = 0; i < policy.feedback.size(); i++) policy.feedback[i] = 1e-3 * std::sin(i);
  policy.sequence = 1;
  policy.Finalize(m.get());
  State state;
  state.Allocate(m.get());
  state.qpos[2] = 1.25;
  state.qpos[3] = 1;
  lcmt_policy msg;
  FillPolicyMessage(policy, state, {"0123456789abcdef", 0, "stand"}, 0, &msg);
  const int size = msg.getEncodedSize();
  std::vector<uint8_t> buffer(size);

  auto per_call_us = [](int calls, auto&& f) {
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < calls; i++) f(i);
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count() / calls;
  };
  PolicyController controller(m.get(), ControllerOptions());
  std::vector<double> ctrl(m->nu);
  std::vector<double> encode, decode, offer, tick;
  lcmt_policy decoded;
  std::string why;
  for (int round = 0; round < 21; round++) {
    encode.push_back(per_call_us(200, [&](int) { msg.encode(buffer.data(), 0, size); }));
    decode.push_back(per_call_us(200, [&](int) { decoded.decode(buffer.data(), 0, size); }));
    offer.push_back(per_call_us(200, [&](int i) {
      decoded.sequence = 1 + round * 1000 + i;
      controller.OfferPolicy(decoded, &why);
    }));
    tick.push_back(per_call_us(2000, [&](int i) {
      state.time = 0.001 * (i % 100);
      controller.Compute(state, ctrl.data());
    }));
  }
  std::printf("policy message %d bytes (16 knots); encode median %.1f us (p10 %.1f, p90 %.1f), decode %.1f us "
              "(%.1f, %.1f), check and hand-over %.1f us (%.1f, %.1f), control tick %.2f us (%.2f, %.2f)\n",
              size, Median(encode), Quantile(encode, 0.1), Quantile(encode, 0.9), Median(decode), Quantile(decode, 0.1),
              Quantile(decode, 0.9), Median(offer), Quantile(offer, 0.1), Quantile(offer, 0.9), Median(tick),
              Quantile(tick, 0.1), Quantile(tick, 0.9));
  CHECK(size > 0);
}

}  // namespace hmpc
