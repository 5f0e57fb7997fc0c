// A lock-free single-producer single-consumer triple buffer.
#pragma once

#include <atomic>
#include <cstdint>

namespace hmpc {

/// Hands the newest value from one writer thread to one reader thread without locks or allocation.
/// The writer fills `write_buffer()` and calls `Publish()`; the reader calls `Fetch()` and then reads
/// `read_buffer()`, which stays untouched by the writer until the reader's next `Fetch()`. Neither side
/// ever sees a half-written value: buffers change hands by one atomic exchange.
template <typename T>
class TripleBuffer {
 public:
  /// Every buffer starts as a copy of `initial` (so the values own their storage before the hot path runs).
  explicit TripleBuffer(const T& initial) : buffers_{initial, initial, initial} {}

  T& write_buffer() { return buffers_[write_]; }

  /// Makes the write buffer the newest value and takes the previous middle buffer to write into next.
  void Publish() {
    const uint8_t old = middle_.exchange(static_cast<uint8_t>(write_ | kFresh), std::memory_order_acq_rel);
    write_ = old & kIndexMask;
  }

  /// Takes the newest published value if there is one; returns true when read_buffer() changed.
  bool Fetch() {
    if (!(middle_.load(std::memory_order_acquire) & kFresh)) return false;
    const uint8_t old = middle_.exchange(read_, std::memory_order_acq_rel);
    read_ = old & kIndexMask;
    return true;
  }

  const T& read_buffer() const { return buffers_[read_]; }
  T& mutable_read_buffer() { return buffers_[read_]; }

 private:
  static constexpr uint8_t kFresh = 0x4;
  static constexpr uint8_t kIndexMask = 0x3;
  T buffers_[3];
  uint8_t write_ = 0;
  uint8_t read_ = 1;
  std::atomic<uint8_t> middle_{2};
};

}  // namespace hmpc
