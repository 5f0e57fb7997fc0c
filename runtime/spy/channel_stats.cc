#include "runtime/spy/channel_stats.h"

#include <algorithm>
#include <cmath>

namespace hmpc {

void ChannelStats::Add(int64_t utime, size_t bytes, bool decoded, const std::string& type, const std::string& why) {
  count_++;
  last_us_ = utime;
  if (decoded) {
    type_ = type;
  } else {
    undecodable_++;
    last_error_ = why;
  }
  recent_.push_back({utime, bytes});
  while (!recent_.empty() && recent_.front().utime < utime - window_us_) recent_.pop_front();
}

ChannelStats::Recent ChannelStats::Over(int64_t now_us) const {
  Recent r;
  const auto first = std::find_if(recent_.begin(), recent_.end(),
                                  [&](const Arrival& a) { return a.utime >= now_us - window_us_; });
  r.messages = static_cast<long>(recent_.end() - first);
  if (r.messages < 2) return r;
  // Between the first and the last arrival in the window: n - 1 intervals, and the bytes that came after the
  // first.
  const double span = (recent_.back().utime - first->utime) / 1e6;
  double sum = 0, sum2 = 0, bytes = 0;
  for (auto a = first + 1; a != recent_.end(); ++a) {
    const double dt = (a->utime - (a - 1)->utime) / 1e6;
    sum += dt;
    sum2 += dt * dt;
    bytes += static_cast<double>(a->bytes);
  }
  const double n = static_cast<double>(r.messages - 1);
  const double mean = sum / n;
  if (span > 0) {
    r.rate_hz = n / span;
    r.bandwidth_bytes_s = bytes / span;
  }
  r.jitter_ms = n > 1 ? 1000 * std::sqrt(std::max(0.0, sum2 / n - mean * mean)) : 0;
  return r;
}

}  // namespace hmpc
