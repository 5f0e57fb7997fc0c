// The estimate beside the truth, when both are on the bus (hmpc up --estimate): the monitor pairs the states on
// HMPC_STATE with those on HMPC_TRUTH by their sequence (an estimated state keeps its sensor reading's, which
// the simulator's truth of that step shares) and says how far apart they are.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hmpc/lcmt_robot_state.hpp"

namespace hmpc {

class EstimateComparison {
 public:
  /// Over the last `window_s` of wall time.
  explicit EstimateComparison(double window_s) : window_us_(static_cast<int64_t>(window_s * 1e6)) {}

  /// A state from HMPC_STATE (`truth` false) or HMPC_TRUTH (true), received at `utime`.
  void Add(const lcmt_robot_state& state, bool truth, int64_t utime);

  struct Figures {
    long pairs = 0;                 ///< states of both kinds with one sequence, in the window
    double velocity_rms = 0;        ///< root linear velocity error, m/s
    double position_max = 0;        ///< root position error, m
    double height_rms = 0;          ///< root height error, m
    double orientation_max = 0;     ///< root orientation error, rad
  };
  /// The figures over the window ending at `now_us`; pairs 0 when the bus carries no pair.
  Figures Over(int64_t now_us) const;

  /// "estimate vs truth (last 2 s, 1998 pairs): root velocity error 0.012 m/s RMS, ..." or "" without pairs.
  std::string Line(int64_t now_us) const;

 private:
  struct Root {
    int64_t sequence = -1;
    double qpos[7] = {0, 0, 0, 1, 0, 0, 0};
    double qvel[3] = {0, 0, 0};
  };
  struct Pair {
    int64_t utime;
    double velocity_sq, position, height_sq, orientation;
  };
  static constexpr int kRing = 512;
  const int64_t window_us_;
  std::array<Root, kRing> states_{}, truths_{};
  std::vector<Pair> pairs_;
};

}  // namespace hmpc
