// ModeChangeLog: a lasting fallback is announced with its start and its end; short flips are folded.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "runtime/control/mode_change_log.h"

namespace hmpc {
namespace {

const char* const kStale = "policy stale: holding the last policy's final knot";
const char* const kNoPolicy = "no policy yet: holding the posture with damping";

// Ticks at 1 kHz over [from, to) seconds; `fallback(t)` gives the reason at time t, or nullptr for the policy.
template <typename Reason>
std::vector<std::string> Feed(ModeChangeLog* log, double from, double to, Reason reason) {
  std::vector<std::string> said;
  for (long n = std::lround(from * 1000); n < std::lround(to * 1000); n++) {
    const double t = n / 1000.0;
    const char* why = reason(t);
    std::array<std::string, 2> lines;
    const int k = log->Tick(t, why ? ControlMode::kFallback : ControlMode::kPolicy, why ? why : "", &lines);
    for (int i = 0; i < k; i++) said.push_back(lines[i]);
  }
  return said;
}

TEST_CASE("mode change log: a fallback that outlasts the bound is announced once, with its start and its end",
          "[mode_change_log]") {
  ModeChangeLog log(0.15, 3);
  // No policy for the first 0.4 s, then the policy, then stale from 2 s to 2.5 s.
  const std::vector<std::string> said = Feed(&log, 0, 4, [](double t) -> const char* {
    if (t < 0.4) return kNoPolicy;
    if (t >= 2 && t < 2.5) return kStale;
    return nullptr;
  });
  REQUIRE(said.size() == 4);
  CHECK(said[0] == std::string("t=0.150 s  FALLBACK -- ") + kNoPolicy + " (since t=0.000 s)");
  CHECK(said[1] == "t=0.400 s  following the policy (after 400 ms in fallback)");
  CHECK(said[2] == std::string("t=2.150 s  FALLBACK -- ") + kStale + " (since t=2.000 s)");
  CHECK(said[3] == "t=2.500 s  following the policy (after 500 ms in fallback)");
  CHECK(log.fallbacks() == 2);
  CHECK(log.short_fallbacks() == 0);
  std::string rest;
  CHECK_FALSE(log.Flush(&rest));
}

TEST_CASE("mode change log: short flips cost two lines a window, and every one is counted", "[mode_change_log]") {
  ModeChangeLog log(0.15, 3);
  // A 20 ms stale flip every 100 ms from 1 s to 5 s: 40 flips. The first is said at once (1.020 s) and opens a
  // window to 4.020 s; the 29 after it in that window are one line at its close. The flip that ends as it closes
  // (4.020 s) is said at once and opens a window the end of the run closes (Flush): 9 more.
  const std::vector<std::string> said = Feed(&log, 0, 5.5, [](double t) -> const char* {
    const long ms = std::lround(t * 1000);
    return ms >= 1000 && ms < 5000 && ms % 100 < 20 ? kStale : nullptr;
  });
  REQUIRE(said.size() == 3);
  CHECK(said[0] == std::string("t=1.020 s  short fallback (20 ms, under the 150 ms bound) -- ") + kStale);
  CHECK(said[1] == std::string("t=4.020 s  29 more short fallbacks in the last 3.0 s (longest 20 ms): 29 x ") + kStale);
  CHECK(said[2] == std::string("t=4.020 s  short fallback (20 ms, under the 150 ms bound) -- ") + kStale);
  std::string rest;
  REQUIRE(log.Flush(&rest));
  CHECK(rest == std::string("t=5.499 s  9 more short fallbacks in the last 1.5 s (longest 20 ms): 9 x ") + kStale);
  CHECK(log.fallbacks() == 40);
  CHECK(log.short_fallbacks() == 40);
  CHECK_FALSE(log.Flush(&rest));
}

TEST_CASE("mode change log: a change of reason begins a new fallback, and a new simulation starts afresh",
          "[mode_change_log]") {
  ModeChangeLog log(0.15, 3);
  const char* const kFuture = "policy from the future (clocks disagree): holding its final knot";
  std::vector<std::string> said = Feed(&log, 0, 1, [&](double t) -> const char* {
    if (t < 0.3) return kNoPolicy;
    if (t < 0.35) return kFuture;  // 50 ms: short
    return nullptr;
  });
  REQUIRE(said.size() == 3);
  CHECK(said[0] == std::string("t=0.150 s  FALLBACK -- ") + kNoPolicy + " (since t=0.000 s)");
  CHECK(said[1] == "t=0.300 s  following the policy (after 300 ms in fallback)");
  CHECK(said[2] == std::string("t=0.350 s  short fallback (50 ms, under the 150 ms bound) -- ") + kFuture);
  // Robot time starts again at 0 (a new hmpc sim): the open window and fallback belong to the old one.
  said = Feed(&log, 0, 0.2, [](double) -> const char* { return kNoPolicy; });
  REQUIRE(said.size() == 1);
  CHECK(said[0] == std::string("t=0.150 s  FALLBACK -- ") + kNoPolicy + " (since t=0.000 s)");
}

}  // namespace
}  // namespace hmpc
