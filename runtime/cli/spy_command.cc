// `hmpc spy`: an lcm-spy for the terminal. A live table per channel (type, count, rate, jitter, bandwidth,
// undecodable, last seen; rates over the last --window seconds), `echo CHANNEL` to print decoded messages, `--log FILE` to read an lcm-logger log
// instead of the network, `--json` for scripts, `--count N` / `--timeout S` with an exit status for CI. Types are
// decoded from .lcm definitions parsed at run time (our own built in; more with --types), never by generated code.
#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "compiler/diagnostics.h"
#include "runtime/cli/commands.h"
#include "runtime/cli/usage_error.h"
#include "runtime/spy/channel_stats.h"
#include "runtime/spy/estimate_comparison.h"
#include "runtime/spy/generic_decoder.h"
#include "runtime/spy/lcm_schema.h"
#include "runtime/system/lcm_process.h"
#include "runtime/system/lcm_transport.h"
#include "runtime/util/json_writer.h"

namespace hmpc {
namespace {

class Spy {
 public:
  Spy(const LcmSchema& schema, std::string echo, bool json, double window)
      : schema_(schema), echo_(std::move(echo)), json_(json), window_(window), comparison_(window) {}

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
    auto it = stats_.find(channel);
    if (it == stats_.end()) it = stats_.emplace(channel, ChannelStats(window_)).first;
    it->second.Add(utime, size, decoded, decoded ? message.type->full_name() : "", why);
    total_++;
    if (decoded && (channel == kStateChannel || channel == kTruthChannel) &&
        message.type->full_name() == "hmpc.lcmt_robot_state") {
      lcmt_robot_state state;
      if (state.decode(data, 0, static_cast<int>(size)) == static_cast<int>(size)) {
        comparison_.Add(state, channel == kTruthChannel, utime);
      }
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

  long total() {
    std::lock_guard<std::mutex> lock(mutex_);
    return total_;
  }

  // When echo's channel has had no message: what was seen instead, with the closest name ("" when it had some,
  // or nothing at all was seen).
  std::string EchoMiss() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (echo_.empty() || echoed_ > 0 || stats_.empty()) return "";
    std::vector<std::string> seen;
    for (const auto& entry : stats_) seen.push_back(entry.first);
    std::string list;
    for (const std::string& c : seen) list += (list.empty() ? "" : ", ") + c;
    const std::string suggestion = compiler::SuggestName(echo_, seen);
    return "no message on '" + echo_ + "'; channels seen: " + list +
           (suggestion.rfind(" (did you mean", 0) == 0 ? suggestion : "");
  }

  // The table, at `now_us` (the wall clock live, the last event's time for a log).
  std::string Table(int64_t now_us, bool as_json) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (as_json) {
      std::vector<std::string> rows;
      for (const auto& [channel, s] : stats_) rows.push_back(Row(channel, s, now_us).str());
      JsonObject o;
      o.AddRaw("channels", rows).Add("messages", static_cast<double>(total_));
      const EstimateComparison::Figures f = comparison_.Over(now_us);
      if (f.pairs > 0) {
        JsonObject c;
        c.Add("pairs", static_cast<double>(f.pairs))
            .Add("velocity_rms_m_s", f.velocity_rms)
            .Add("position_max_m", f.position_max)
            .Add("height_rms_m", f.height_rms)
            .Add("orientation_max_rad", f.orientation_max);
        o.Add("estimate_vs_truth", c);
      }
      return o.str() + "\n";
    }
    char line[300];
    char window[32];
    std::snprintf(window, sizeof(window), "(last %g s)", window_);
    std::snprintf(line, sizeof(line), "%-16s %-28s %8s %9s %10s %11s %6s %9s  rate, jitter, bandwidth %s\n", "channel",
                  "type", "count", "rate Hz", "jitter ms", "bandwidth", "undec.", "last seen", window);
    std::string out = line;
    for (const auto& [channel, s] : stats_) {
      const ChannelStats::Recent r = s.Over(now_us);
      std::snprintf(line, sizeof(line), "%-16s %-28s %8ld %9.1f %10.3f %8.1f kB/s %6ld %7.2f s\n", channel.c_str(),
                    s.type().c_str(), s.count(), r.rate_hz, r.jitter_ms, r.bandwidth_bytes_s / 1024, s.undecodable(),
                    (now_us - s.last_us()) / 1e6);
      out += line;
    }
    return out + comparison_.Line(now_us);
  }

 private:
  JsonObject Row(const std::string& channel, const ChannelStats& s, int64_t now_us) const {
    const ChannelStats::Recent r = s.Over(now_us);
    JsonObject o;
    o.Add("channel", channel)
        .Add("type", s.type())
        .Add("count", static_cast<double>(s.count()))
        .Add("rate_hz", r.rate_hz)
        .Add("jitter_ms", r.jitter_ms)
        .Add("bandwidth_bytes_s", r.bandwidth_bytes_s)
        .Add("window_s", window_)
        .Add("undecodable", static_cast<double>(s.undecodable()))
        .Add("last_seen_s", (now_us - s.last_us()) / 1e6);
    if (!s.last_error().empty()) o.Add("last_error", s.last_error());
    return o;
  }

  const LcmSchema& schema_;
  std::string echo_;
  bool json_;
  double window_;
  std::mutex mutex_;
  std::map<std::string, ChannelStats> stats_;
  long total_ = 0, echoed_ = 0;
  EstimateComparison comparison_;  // when both the estimate and the truth are on the bus
};

}  // namespace

int SpyCommand(const std::vector<std::string>& args) {
  ArgumentCursor cursor(args, "spy");
  std::string url, log, echo;
  std::vector<std::string> types = {HMPC_LCMTYPES_DIR};
  bool json = false;
  long count = 0;
  double timeout = 0, window = 2;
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
    } else if (a == "--window") {
      window = cursor.Number(a, 0.1, 3600);
    } else {
      cursor.Unknown(a, {"echo", "--url", "--log", "--types", "--json", "--count", "--timeout", "--window"});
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
  Spy spy(schema, echo, json, window);
  const bool table = echo.empty();

  if (!log.empty()) {
    lcm::LogFile file(log, "r");
    if (!file.good()) {
      std::fprintf(stderr, "hmpc spy: error: cannot read the log '%s'\n", log.c_str());
      return 1;
    }
    // LCM's reader skips what is not an event to the next one it recognizes, and stops at one cut short: the
    // events' bytes against the file's size tell whether it read the log whole.
    int64_t last = 0;
    long events = 0;
    long long event_bytes = 0;
    while (const lcm::LogEvent* e = file.readNextEvent()) {
      events++;
      event_bytes += 28 + e->channel.size() + e->datalen;  // sync word, number, time, two lengths, then both
      spy.Handle(e->channel, static_cast<const uint8_t*>(e->data), static_cast<size_t>(e->datalen), e->timestamp);
      last = e->timestamp;
      if (count > 0 && spy.counted() >= count) break;
    }
    const bool stopped_early = count > 0 && spy.counted() >= count;
    struct stat info {};
    const long long size = stat(log.c_str(), &info) == 0 ? static_cast<long long>(info.st_size) : -1;
    if (!stopped_early && size >= 0 && event_bytes != size) {
      std::fprintf(stderr, "hmpc spy: error: the log '%s' is not an lcm-logger log read whole: %lld of its %lld bytes are "
                   "%ld events, the rest is not (corrupt, cut short, or another format)\n", log.c_str(), event_bytes,
                   size, events);
      if (table && events > 0) std::fputs(spy.Table(last, json).c_str(), stdout);
      return 1;
    }
    if (table) std::fputs(spy.Table(last, json).c_str(), stdout);
    const std::string miss = spy.EchoMiss();
    if (!miss.empty()) {
      std::fprintf(stderr, "hmpc spy: %s\n", miss.c_str());
      return 1;
    }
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
  // Silence for a few seconds gets one line saying what the spy listens on and why it may hear nothing; an
  // echo whose channel stays silent while others talk gets the channels seen.
  const auto hint_time = start + std::chrono::seconds(3);
  bool hinted = false;
  for (;;) {
    lcm->handleTimeout(20);
    const auto now = std::chrono::steady_clock::now();
    const bool done = StopToken().stop_requested() || (count > 0 && spy.counted() >= count) ||
                      (timeout > 0 && std::chrono::duration<double>(now - start).count() >= timeout);
    if (!hinted && now >= hint_time) {
      hinted = true;
      if (spy.total() == 0) {
        std::fprintf(stderr, "hmpc spy: nothing received on %s in 3 s: is the system running on this URL, and in "
                     "this network namespace (a system started by scripts/netns-run.sh is heard only inside it)?\n",
                     ResolveLcmUrl(url).c_str());
      } else if (const std::string miss = spy.EchoMiss(); !miss.empty()) {
        std::fprintf(stderr, "hmpc spy: %s\n", miss.c_str());
      }
    }
    // Text: a fresh table every second; JSON: one object, at the end.
    if (table && ((!json && now >= next_table) || done)) {
      next_table += std::chrono::seconds(1);
      std::fputs(spy.Table(NowMicros(), json).c_str(), stdout);
      if (!json) std::fputs("\n", stdout);
      std::fflush(stdout);
    }
    if (done) break;
  }
  if (const std::string miss = spy.EchoMiss(); !miss.empty() && !hinted) {
    std::fprintf(stderr, "hmpc spy: %s\n", miss.c_str());
  }
  if (count > 0 && spy.counted() < count) {
    std::fprintf(stderr, "hmpc spy: %ld of %ld messages before the timeout\n", spy.counted(), count);
    return 1;
  }
  return 0;
}

}  // namespace hmpc
