// KeepUpReport: one line per window in which the planner fell behind, none otherwise.
#include <cmath>
#include <string>

#include <catch2/catch.hpp>

#include "runtime/util/keep_up_report.h"

namespace hmpc {
namespace {

// Ticks at 1 kHz from `from` to `to` seconds; every `behind_every`-th one is behind (0: none). Returns the
// reports made, the last one in `line`.
int Feed(KeepUpReport* report, double from, double to, int behind_every, std::string* line) {
  int reports = 0;
  for (long n = std::lround(from * 1000); n < std::lround(to * 1000); n++) {
    const double t = n / 1000.0;
    std::string text;
    const bool behind = behind_every > 0 && n % behind_every == 0;
    if (report->Sample(t, behind, behind ? 200.0 + n % 7 : 5.0, &text)) {
      reports++;
      *line = text;
    }
  }
  return reports;
}

TEST_CASE("keep-up report: once per window behind, with the share and the worst figure, silent when keeping up",
          "[keep_up]") {
  KeepUpReport report(3, 0.25, "of the control ticks in fallback", "ms of policy age");
  std::string line;
  // 6 s keeping up (one tick in ten behind: 10 %, under the quarter): nothing.
  CHECK(Feed(&report, 0, 6, 10, &line) == 0);
  // 6 s with every other tick behind: the windows 6-9 s and 9-12 s report, each when the tick at its end
  // closes it.
  CHECK(Feed(&report, 6, 12.001, 2, &line) == 2);
  CHECK(report.windows_behind() == 2);
  INFO(line);
  CHECK(line.find("the planner is not keeping up: 50 % of the control ticks in fallback in the last 3 s (worst 206 "
                  "ms of policy age)") == 0);
  CHECK(line.find("--lockstep") != std::string::npos);
  // Back to keeping up: no more lines.
  CHECK(Feed(&report, 12.001, 20, 0, &line) == 0);
  CHECK(report.windows_behind() == 2);
}

TEST_CASE("keep-up report: the share is strict and the window is robot time", "[keep_up]") {
  KeepUpReport report(5, 0.5, "of the progress reports with a policy lag over 45 ms", "ms");
  std::string line;
  // One report a second: half behind is not "more than half".
  for (int i = 0; i < 5; i++) CHECK_FALSE(report.Sample(i, i % 2 == 0 && i < 4, 80, &line));
  CHECK_FALSE(report.Sample(5, false, 10, &line));  // closes 0-5 s: 2 of 5 behind
  for (int i = 6; i < 10; i++) CHECK_FALSE(report.Sample(i, true, 60 + i, &line));
  CHECK(report.Sample(10, true, 90, &line));  // closes 5-10 s: 4 of 5 behind
  CHECK(line.find("80 % of the progress reports with a policy lag over 45 ms in the last 5 s (worst 69 ms)") !=
        std::string::npos);
}

}  // namespace
}  // namespace hmpc
