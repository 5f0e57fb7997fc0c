// The planner's command-line flags (runtime/cli/planner_flags): they override a scenario's planner settings
// whatever their order on the line, they survive being handed on (`hmpc up` to `hmpc plan`) exactly, and a
// value out of range is a usage error naming the flag.
#include <catch2/catch.hpp>

#include "runtime/cli/planner_flags.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

PlannerFlagValues ParseAll(const std::vector<std::string>& args) {
  ArgumentCursor cursor(args, "test");
  PlannerFlagValues values;
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (!values.Parse(a, cursor)) cursor.Unknown(a, PlannerFlags());
  }
  return values;
}

// The options a command ends with: defaults, then the scenario's settings, then the flags.
IlqgOptions Effective(const std::string& scenario, const PlannerFlagValues& values) {
  IlqgOptions options;
  values.settings().Over(test::BuiltinScenario(scenario).planning).ApplyTo(&options);
  return options;
}

void RequireSame(const IlqgOptions& a, const IlqgOptions& b) {
  CHECK(a.threads == b.threads);
  CHECK(a.schedule.knots == b.schedule.knots);
  CHECK(a.schedule.horizon == b.schedule.horizon);
  CHECK(a.fd_stride == b.fd_stride);
  CHECK(a.max_substep == b.max_substep);
  CHECK(a.sweeps == b.sweeps);
  CHECK(a.line_search_batch == b.line_search_batch);
  CHECK(a.predict_transitions == b.predict_transitions);
  CHECK(a.plan_ahead == b.plan_ahead);
}

}  // namespace

TEST_CASE("planner flags override the scenario's planner settings and keep the rest", "[cli]") {
  // The shuffle plans with 10 ms substeps, every knot differentiated and 5 sweeps.
  const IlqgOptions scenario_only = Effective("shuffle", PlannerFlagValues());
  REQUIRE(scenario_only.sweeps == 5);
  REQUIRE(scenario_only.fd_stride == 1);
  REQUIRE(scenario_only.max_substep == 0.01);

  const IlqgOptions o = Effective("shuffle", ParseAll({"--sweeps", "2", "--knots", "24", "--no-predict"}));
  CHECK(o.sweeps == 2);
  CHECK(o.schedule.knots == 24);
  CHECK_FALSE(o.predict_transitions);
  // Not named: the scenario's values and the defaults stay.
  CHECK(o.fd_stride == 1);
  CHECK(o.max_substep == 0.01);
  CHECK(o.schedule.horizon == IlqgOptions().schedule.horizon);
  CHECK(o.threads == IlqgOptions().threads);

  // A flag given twice keeps the last value.
  CHECK(Effective("stand", ParseAll({"--sweeps", "3", "--sweeps", "4"})).sweeps == 4);
}

TEST_CASE("planner flags handed on as arguments give the same settings", "[cli]") {
  const PlannerFlagValues none;
  CHECK(none.ToArguments().empty());
  const PlannerFlagValues all = ParseAll({"--threads", "1", "--knots", "20", "--horizon", "0.7", "--fd-stride", "3",
                                          "--substep", "0.0123456789", "--sweeps", "6", "--ls-batch", "2",
                                          "--no-predict", "--no-plan-ahead"});
  const PlannerFlagValues again = ParseAll(all.ToArguments());
  for (const char* scenario : {"stand", "walk"}) {
    INFO(scenario);
    RequireSame(Effective(scenario, all), Effective(scenario, again));
  }
  CHECK(Effective("walk", again).max_substep == 0.0123456789);
  CHECK(Effective("walk", again).schedule.horizon == 0.7);
  CHECK_FALSE(Effective("walk", again).plan_ahead);
  CHECK(Effective("walk", none).plan_ahead);
}

TEST_CASE("a planner flag out of range or without its value is a usage error naming it", "[cli]") {
  CHECK_THROWS_WITH(ParseAll({"--sweeps", "0"}), "test: --sweeps expects an integer in [1, 20], got '0'");
  CHECK_THROWS_WITH(ParseAll({"--horizon", "9"}), "test: --horizon expects a number in [0.05, 5], got '9'");
  CHECK_THROWS_WITH(ParseAll({"--substep"}), "test: --substep needs a value");
  CHECK_THROWS_AS(ParseAll({"--sweep", "2"}), UsageError);
}

}  // namespace hmpc
