// A fixed pool of worker threads for the planner's parallel phases.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace hmpc {

/// Runs index-parallel loops on `threads` threads: the calling thread works as worker 0 and
/// `threads - 1` helpers as workers 1..threads-1. Work items are handed out dynamically, so a slow
/// item (a knot with many contacts) does not hold back the rest. Not for the 1 kHz path: it locks.
class ThreadPool {
 public:
  /// `threads` <= 0 means one per hardware core.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return size_; }

  /// Calls fn(index, worker) for index in [0, count), spread over the workers; returns when all are done.
  /// Not reentrant: call it from one thread at a time.
  void ParallelFor(int count, const std::function<void(int index, int worker)>& fn);

 private:
  void WorkerLoop(int worker);
  void RunItems(int worker);

  int size_ = 1;
  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(int, int)>* job_ = nullptr;
  int count_ = 0;
  int next_ = 0;
  int busy_ = 0;
  unsigned generation_ = 0;
  bool stop_ = false;
};

}  // namespace hmpc
