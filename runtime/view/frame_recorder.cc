#include "runtime/view/frame_recorder.h"

#include <algorithm>
#include <cmath>

namespace hmpc {

FrameRecorder::FrameRecorder(int nq, double seconds, double fps)
    : nq_(nq), fps_(fps), capacity_(static_cast<int>(std::ceil(std::max(seconds, 0.0) * fps)) + 1) {
  times_.resize(capacity_);
  qpos_.resize(static_cast<size_t>(capacity_) * nq_);
  costs_.resize(capacity_);
}

void FrameRecorder::Record(double time, const double* qpos, int cost) {
  int count = count_.load(std::memory_order_relaxed);  // only this thread writes it
  if (count + dropped_ == 0) first_ = time;
  // The frames due by `time`: frame k is due at first_ + k / fps_. Half a microsecond of slack: the physics
  // step's time is a sum of steps and lands just short of a frame's.
  const double due_frames = std::floor((time - first_ + 5e-7) * fps_) + 1;
  if (!(due_frames > count + dropped_)) return;  // also a time before the first, or NaN
  // Every frame that has come due shows this state: a gap in the states (a log's) repeats it, so that the
  // video keeps sim time.
  const int due = static_cast<int>(std::min<double>(due_frames, 1 << 30));
  while (count < capacity_ && count + dropped_ < due) {
    times_[count] = time;
    std::copy(qpos, qpos + nq_, qpos_.begin() + static_cast<size_t>(count) * nq_);
    costs_[count] = cost;
    count_.store(++count, std::memory_order_release);
  }
  dropped_ = std::max(dropped_, due - count);
}

}  // namespace hmpc
