// What `hmpc view` sees of a running system: the newest robot state, planner status and policy from LCM,
// received on the endpoint's thread and read by the window's thread under one lock (neither is the 1 kHz
// path), and the operator's commands sent back the way `hmpc op` sends them.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "hmpc/lcmt_operator_command.hpp"
#include "hmpc/lcmt_planner_status.hpp"
#include "hmpc/lcmt_policy.hpp"
#include "hmpc/lcmt_robot_state.hpp"
#include "runtime/system/lcm_process.h"

namespace hmpc {

/// The newest of each message, and how many of each arrived (a count that grows tells the reader it is new).
struct LiveSnapshot {
  lcmt_robot_state state{};    // generated LCM types leave members unset
  lcmt_planner_status status{};
  lcmt_policy policy{};
  long states = 0, statuses = 0, policies = 0;
};

class LiveFeed {
 public:
  /// Subscribes to the state, status and policy channels of `url` (ResolveLcmUrl) and starts receiving. Null and
  /// why when LCM cannot start.
  static std::unique_ptr<LiveFeed> Open(const std::string& url, std::string* error);
  ~LiveFeed();  ///< stops receiving before the messages it holds go

  /// A copy of the newest messages. Copying the state and status is cheap; the policy (about 150 kB) is copied
  /// only when `with_policy` and a new one came since `policies_seen`.
  void Read(LiveSnapshot* snapshot, bool with_policy);

  /// Sends `command` with a fresh id (returned), as `hmpc op` does; the planner answers in its status.
  int64_t Send(lcmt_operator_command command);

 private:
  LiveFeed() = default;
  void OnState(const lcm::ReceiveBuffer* rbuf, const std::string&);
  void OnStatus(const lcm::ReceiveBuffer* rbuf, const std::string&);
  void OnPolicy(const lcm::ReceiveBuffer* rbuf, const std::string&);
  // Decodes a message into the newest of its kind and counts it (a malformed one is dropped).
  template <typename T>
  void Store(const lcm::ReceiveBuffer* rbuf, T LiveSnapshot::*newest, long LiveSnapshot::*count);

  std::unique_ptr<LcmEndpoint> endpoint_;
  std::mutex mutex_;
  LiveSnapshot latest_;
  int64_t last_id_ = 0;
};

}  // namespace hmpc
