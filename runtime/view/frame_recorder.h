// The frames of a video, recorded while a run goes: the robot's `qpos` and the active cost every 1/fps seconds
// of sim time, into storage allocated up front, so that Record can run on the 1 kHz thread. A lockstep run's
// video therefore shows sim time: a run slower than real time still plays at real speed. One thread records;
// another may read the frames recorded so far (frames() is their count, published after each frame's data).
#pragma once

#include <mujoco/mujoco.h>

#include <atomic>
#include <vector>

namespace hmpc {

class FrameRecorder {
 public:
  /// Room for `seconds` of sim time at `fps` frames a second (and one frame more) of a model with `nq`.
  FrameRecorder(int nq, double seconds, double fps);
  /// Records the frames whose time has come (the first call's time, then every 1/fps after it) as this state;
  /// `cost` is the active cost's index (-1: none). Frames past the room allocated are counted, not kept.
  void Record(double time, const double* qpos, int cost);
  void Record(const mjData* d, int cost) { Record(d->time, d->qpos, cost); }

  int frames() const { return count_.load(std::memory_order_acquire); }
  int dropped() const { return dropped_; }
  double fps() const { return fps_; }
  double time(int frame) const { return times_[frame]; }
  const double* qpos(int frame) const { return qpos_.data() + static_cast<size_t>(frame) * nq_; }
  int cost(int frame) const { return costs_[frame]; }

 private:
  int nq_;
  double fps_;
  int capacity_;
  std::atomic<int> count_{0};
  int dropped_ = 0;
  double first_ = 0;
  std::vector<double> times_, qpos_;
  std::vector<int> costs_;
};

}  // namespace hmpc
