// `hmpc spy`: an lcm-spy for the terminal. A live table per channel (type, count, rate, jitter, bandwidth,
// undecodable, last seen), `echo CHANNEL` to print decoded messages, `--log FILE` to read an lcm-logger log
// instead of the network, `--json` for scripts, `--count N` / `--timeout S` with an exit status for CI. Types are
// decoded from .lcm definitions parsed at run time (our own built in; more with --types), never by generated code.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "runtime/cli/commands.h"
#include "runtime/cli/usage_error.h"
#include "runtime/spy/generic_decoder.h"
#include "runtime/spy/lcm_schema.h"
#include "runtime/system/lcm_process.h"
#include "runtime/system/lcm_transport.h"
#include "runtime/util/json_writer.h"

namespace hmpc {
namespace {

struct ChannelStats {
  std::string type = "?";
  long count = 0;
  long undecodable = 0;
  long bytes = 0;
  int64_t first_us = 0, last_us = 0;
  // Inter-arrival times, for the jitter (standard deviation), over the whole run.
  double sum = 0, sum2 = 0;
  long intervals = 0;
  std::string last_error;
};

class Spy {
 public:
  Spy(const LcmSchema& schema, std::string echo, bool json) : schema_(schema), echo_(std::move(echo)), json_(json) {}

  void OnMessage(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    Handle(channel, static_cast<const uint8_t*>(rbuf->data), rbuf->data_size, rbuf->recv_utime);
  }

  void Handle(const std::string& channel, const uint8_t* data, size_t size, int64_t utime) {
    if (channel == "LCM_SELF_TEST") return;  // every subscribing process sends one
    DecodedMessage message;
    std::string why;
    const bool echoing = !echo_.empty() && channel == echo_;
    const bool decoded = DecodeMessage(schema_, data, size, &message, &why, echoing);
    std::lock_guard<std::mutex> lock(mutex_);
    ChannelStats& s = stats_[channel];
    if (s.count > 0) {
      const double dt = (utime - s.last_us) / 1e6;
      s.sum += dt;
      s.sum2 += dt * dt;
      s.intervals++;
    } else {
      s.first_us = utime;
    }
    s.count++;
    s.bytes += static_cast<long>(size);
    s.last_us = utime;
    total_++;
    if (decoded) {
      s.type = message.type->full_name();
    } else {
      s.undecodable++;
      s.last_error = why;
    }
    if (!echo_.empty() && channel == echo_) {
      echoed_++;
      if (json_) {
        JsonObject o;
        o.Add("channel", channel).Add("utime", static_cast<double>(utime)).Add("decoded", decoded);
        if (decoded) o.Add("type", message.type->full_name());
        if (!decoded) o.Add("error", why);
        std::string line = o.str();
        if (decoded) {
          line.pop_back();
          line += ",\"fields\":" + FormatMessageJson(message) + "}";
        }
        std::printf("%s\n", line.c_str());
      } else if (decoded) {
        std::printf("%s (%s, %zu bytes):\n%s", channel.c_str(), message.type->full_name().c_str(), size,
                    FormatMessageText(message).c_str());
      } else {
        std::printf("%s: undecodable (%zu bytes): %s\n", channel.c_str(), size, why.c_str());
      }
      std::fflush(stdout);
    }
  }

  long counted() {
    std::lock_guard<std::mutex> lock(mutex_);
    return echo_.empty() ? total_ : echoed_;
  }

  // The table, at `now_us` (the wall clock live, the last event's time for a log).
  std::string Table(int64_t now_us, bool as_json) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (as_json) {
      std::vector<std::string> rows;
      for (const auto& [channel, s] : stats_) rows.push_back(Row(channel, s, now_us).str());
      JsonObject o;
      o.AddRaw("channels", rows).Add("messages", static_cast<double>(total_));
      return o.str() + "\n";
    }
    char line[300];
    std::snprintf(line, sizeof(line), "%-16s %-28s %8s %9s %10s %11s %6s %9s\n", "channel", "type", "count", "rate Hz",
                  "jitter ms", "bandwidth", "undec.", "last seen");
    std::string out = line;
    for (const auto& [channel, s] : stats_) {
      const double span = (s.last_us - s.first_us) / 1e6;
      const double rate = span > 0 ? (s.count - 1) / span : 0;
      const double mean = s.intervals ? s.sum / s.intervals : 0;
      const double jitter = s.intervals > 1 ? std::sqrt(std::max(0.0, s.sum2 / s.intervals - mean * mean)) : 0;
      const double bandwidth = span > 0 ? s.bytes / span / 1024 : 0;
      std::snprintf(line, sizeof(line), "%-16s %-28s %8ld %9.1f %10.3f %8.1f kB/s %6ld %7.2f s\n", channel.c_str(),
                    s.type.c_str(), s.count, rate, 1000 * jitter, bandwidth, s.undecodable, (now_us - s.last_us) / 1e6);
      out += line;
    }
    return out;
  }

 private:
  JsonObject Row(const std::string& channel, const ChannelStats& s, int64_t now_us) const {
    const double span = (s.last_us - s.first_us) / 1e6;
    const double mean = s.intervals ? s.sum / s.intervals : 0;
    JsonObject o;
    o.Add("channel", channel)
        .Add("type", s.type)
        .Add("count", static_cast<double>(s.count))
        .Add("rate_hz", span > 0 ? (s.count - 1) / span : 0.0)
        .Add("jitter_ms", s.intervals > 1 ? 1000 * std::sqrt(std::max(0.0, s.sum2 / s.intervals - mean * mean)) : 0.0)
        .Add("bandwidth_bytes_s", span > 0 ? s.bytes / span : 0.0)
        .Add("undecodable", static_cast<double>(s.undecodable))
        .Add("last_seen_s", (now_us - s.last_us) / 1e6);
    if (!s.last_error.empty()) o.Add("last_error", s.last_error);
    return o;
  }

  const LcmSchema& schema_;
  std::string echo_;
  bool json_;
  std::mutex mutex_;
  std::map<std::string, ChannelStats> stats_;
  long total_ = 0, echoed_ = 0;
};

}  // namespace

int SpyCommand(const std::vector<std::string>& args) {
  ArgumentCursor cursor(args, "spy");
  std::string url, log, echo;
  std::vector<std::string> types = {HMPC_LCMTYPES_DIR};
  bool json = false;
  long count = 0;
  double timeout = 0;
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (a == "echo") {
      if (cursor.done()) throw UsageError("spy: echo needs a CHANNEL");
      echo = cursor.Next();
    } else if (a == "--url") {
      url = cursor.Value(a);
    } else if (a == "--log") {
      log = cursor.Value(a);
    } else if (a == "--types") {
      types.push_back(cursor.Value(a));
    } else if (a == "--json") {
      json = true;
    } else if (a == "--count") {
      count = cursor.Integer(a, 1, 1 << 30);
    } else if (a == "--timeout") {
      timeout = cursor.Number(a, 0.01, 1e6);
    } else {
      cursor.Unknown(a, {"echo", "--url", "--log", "--types", "--json", "--count", "--timeout"});
    }
  }
  LcmSchema schema;
  std::string error;
  for (const std::string& t : types) {
    if (!schema.Load(t, &error)) {
      std::fprintf(stderr, "hmpc spy: error: %s\n", error.c_str());
      return 1;
    }
  }
  Spy spy(schema, echo, json);
  const bool table = echo.empty();

  if (!log.empty()) {
    lcm::LogFile file(log, "r");
    if (!file.good()) {
      std::fprintf(stderr, "hmpc spy: error: cannot read the log '%s'\n", log.c_str());
      return 1;
    }
    int64_t last = 0;
    while (const lcm::LogEvent* e = file.readNextEvent()) {
      spy.Handle(e->channel, static_cast<const uint8_t*>(e->data), static_cast<size_t>(e->datalen), e->timestamp);
      last = e->timestamp;
      if (count > 0 && spy.counted() >= count) break;
    }
    if (table) std::fputs(spy.Table(last, json).c_str(), stdout);
    if (count > 0 && spy.counted() < count) {
      std::fprintf(stderr, "hmpc spy: %ld of %ld messages in the log\n", spy.counted(), count);
      return 1;
    }
    return 0;
  }

  std::unique_ptr<lcm::LCM> lcm = OpenLcm(url, &error);
  if (!lcm) {
    std::fprintf(stderr, "hmpc spy: error: %s\n", error.c_str());
    return 1;
  }
  lcm->subscribe(".*", &Spy::OnMessage, &spy);
  InstallStopSignals();
  const auto start = std::chrono::steady_clock::now();
  auto next_table = start + std::chrono::seconds(1);
  for (;;) {
    lcm->handleTimeout(20);
    const auto now = std::chrono::steady_clock::now();
    const bool done = StopToken().stop_requested() || (count > 0 && spy.counted() >= count) ||
                      (timeout > 0 && std::chrono::duration<double>(now - start).count() >= timeout);
    // Text: a fresh table every second; JSON: one object, at the end.
    if (table && ((!json && now >= next_table) || done)) {
      next_table += std::chrono::seconds(1);
      std::fputs(spy.Table(NowMicros(), json).c_str(), stdout);
      if (!json) std::fputs("\n", stdout);
      std::fflush(stdout);
    }
    if (done) break;
  }
  if (count > 0 && spy.counted() < count) {
    std::fprintf(stderr, "hmpc spy: %ld of %ld messages before the timeout\n", spy.counted(), count);
    return 1;
  }
  return 0;
}

}  // namespace hmpc
