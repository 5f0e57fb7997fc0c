// `hmpc op`: the operator console. Sends one command to the planner and waits for its answer in the planner's
// status: accepted, or refused with the reason. `hmpc op status` shows the active cost and its terms.
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "hmpc/lcmt_operator_command.hpp"
#include "hmpc/lcmt_planner_status.hpp"
#include "runtime/cli/commands.h"
#include "runtime/cli/usage_error.h"
#include "runtime/system/lcm_transport.h"

namespace hmpc {
namespace {

class StatusWatch {
 public:
  void OnStatus(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    lcmt_planner_status s{};  // generated LCM types leave members unset
    if (!Decode(rbuf, &s)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = s;
    count_++;
    if (s.command_id == wanted_) {
      answer_ = s;
      answered_ = true;
    }
  }
  void Want(int64_t id) {
    std::lock_guard<std::mutex> lock(mutex_);
    wanted_ = id;
  }
  bool Answer(lcmt_planner_status* s) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (answered_) *s = answer_;
    return answered_;
  }
  bool Latest(lcmt_planner_status* s) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (count_ > 0) *s = latest_;
    return count_ > 0;
  }

 private:
  std::mutex mutex_;
  lcmt_planner_status latest_, answer_;
  long count_ = 0;
  int64_t wanted_ = -1;
  bool answered_ = false;
};

double ParseNumber(const std::string& text, const std::string& what) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') throw UsageError("op: " + what + ": '" + text + "' is not a number");
  return v;
}

}  // namespace

int OpCommand(const std::vector<std::string>& args) {
  std::string url;
  double timeout = 5;
  std::vector<std::string> words;
  ArgumentCursor cursor(args, "op");
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (a == "--url") {
      url = cursor.Value(a);
    } else if (a == "--timeout") {
      timeout = cursor.Number(a, 0.1, 600);
    } else {
      words.push_back(a);
    }
  }
  const char* usage = "op: usage: hmpc op [--url URL] [--timeout S] status | switch COST | weight [COST.]TERM VALUE | "
                      "set PARAMETER V1 [V2 ...] | pause | resume";
  if (words.empty()) throw UsageError(usage);
  lcmt_operator_command command{};  // generated LCM types leave members unset
  const std::string verb = words[0];
  if (verb == "switch" && words.size() == 2) {
    command.kind = lcmt_operator_command::SWITCH_COST;
    command.cost = words[1];
  } else if (verb == "weight" && words.size() == 3) {
    command.kind = lcmt_operator_command::SET_WEIGHT;
    const size_t dot = words[1].find('.');
    command.cost = dot == std::string::npos ? "" : words[1].substr(0, dot);
    command.term = dot == std::string::npos ? words[1] : words[1].substr(dot + 1);
    command.values = {ParseNumber(words[2], "weight")};
  } else if (verb == "set" && words.size() >= 3) {
    command.kind = lcmt_operator_command::SET_PARAMETER;
    command.parameter = words[1];
    for (size_t i = 2; i < words.size(); i++) command.values.push_back(ParseNumber(words[i], "parameter value"));
  } else if ((verb == "pause" || verb == "resume") && words.size() == 1) {
    command.kind = verb == "pause" ? lcmt_operator_command::PAUSE : lcmt_operator_command::RESUME;
  } else if (verb != "status" || words.size() != 1) {
    throw UsageError(usage);
  }
  command.nvalues = static_cast<int32_t>(command.values.size());

  std::string error;
  std::unique_ptr<lcm::LCM> lcm = OpenLcm(url, &error);
  if (!lcm) {
    std::fprintf(stderr, "hmpc op: error: %s\n", error.c_str());
    return 1;
  }
  StatusWatch watch;
  lcm->subscribe(kStatusChannel, &StatusWatch::OnStatus, &watch);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                                std::chrono::duration<double>(timeout));
  lcmt_planner_status status{};  // generated LCM types leave members unset
  if (verb == "status") {
    while (!watch.Latest(&status) && std::chrono::steady_clock::now() < deadline) lcm->handleTimeout(50);
    if (!watch.Latest(&status)) {
      std::fprintf(stderr, "hmpc op: no status from the planner in %g s (is hmpc plan running?)\n", timeout);
      return 1;
    }
    std::printf("planner at t=%.2f s%s: cost '%s', total %.4f, iteration %.1f ms, policy lag %.1f ms, "
                "regularization %.3g, step %.2f, %d switches%s%s\n",
                status.plan_time, status.paused ? " (PAUSED)" : "", status.active_cost.c_str(), status.cost,
                status.iteration_ms, status.policy_lag_ms, status.regularization, status.step, status.switch_count,
                status.last_switch.empty() ? "" : ", last: ", status.last_switch.c_str());
    std::printf("costs:");
    for (int k = 0; k < status.ncosts; k++) {
      std::printf(" %s%s", status.cost_names[k].c_str(), status.cost_names[k] == status.active_cost ? " (active)" : "");
    }
    std::printf("\n%-28s %12s %12s\n", "term", "weight", "cost now");
    for (int k = 0; k < status.nterms; k++) {
      std::printf("%-28s %12g %12.5g\n", status.term_name[k].c_str(), status.term_weight[k], status.term_cost[k]);
    }
    return 0;
  }
  command.id = NowMicros();
  command.utime = command.id;
  watch.Want(command.id);
  // The planner may be between iterations: send again until an answer comes (the id makes repeats harmless
  // to read, and the planner answers each).
  auto next_send = std::chrono::steady_clock::now();
  while (!watch.Answer(&status) && std::chrono::steady_clock::now() < deadline) {
    if (std::chrono::steady_clock::now() >= next_send) {
      lcm->publish(kCommandChannel, &command);
      next_send += std::chrono::seconds(100);  // once: the planner queues every command it receives
    }
    lcm->handleTimeout(20);
  }
  if (!watch.Answer(&status)) {
    std::fprintf(stderr, "hmpc op: no answer from the planner in %g s (is hmpc plan running, on the same URL?)\n",
                 timeout);
    return 1;
  }
  std::printf("%s: %s\n", status.command_accepted ? "accepted" : "REFUSED", status.command_message.c_str());
  return status.command_accepted ? 0 : 1;
}

}  // namespace hmpc
