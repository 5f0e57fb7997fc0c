// One channel's traffic as `hmpc spy` shows it: totals since its first message, and the rate, jitter and
// bandwidth over a recent window (as lcm-spy shows them), so that a channel that slows down or stops shows it
// within the window instead of being averaged over the whole session.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>

namespace hmpc {

class ChannelStats {
 public:
  /// `window_s`: how far back the recent figures look (seconds, > 0).
  explicit ChannelStats(double window_s = 2.0) : window_us_(static_cast<int64_t>(window_s * 1e6)) {}

  /// One message received at `utime` (microseconds), `bytes` long; `type` when it decoded, else `why` not.
  void Add(int64_t utime, size_t bytes, bool decoded, const std::string& type, const std::string& why);

  struct Recent {
    long messages = 0;            ///< in the window
    double rate_hz = 0;           ///< messages a second between the window's first and last
    double jitter_ms = 0;         ///< standard deviation of the intervals between them
    double bandwidth_bytes_s = 0; ///< bytes a second between them
  };
  /// The figures over the window that ends at `now_us` (messages received after it count as in it).
  Recent Over(int64_t now_us) const;

  long count() const { return count_; }
  long undecodable() const { return undecodable_; }
  int64_t last_us() const { return last_us_; }
  const std::string& type() const { return type_; }
  const std::string& last_error() const { return last_error_; }

 private:
  struct Arrival {
    int64_t utime;
    size_t bytes;
  };
  int64_t window_us_;
  std::deque<Arrival> recent_;  // the arrivals within a window of the newest (older ones dropped)
  long count_ = 0, undecodable_ = 0;
  int64_t last_us_ = 0;
  std::string type_ = "?";
  std::string last_error_;
};

}  // namespace hmpc
