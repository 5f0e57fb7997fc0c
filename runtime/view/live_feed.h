// What `hmpc view` sees of a running system over LCM: the newest robot state, planner status and policy,
// received on the endpoint's thread and read by the window's thread under one lock (neither is the 1 kHz
// path), and the operator's commands sent back the way `hmpc op` sends them.
#pragma once

#include <cstdint>
#include <array>
#include <memory>
#include <mutex>
#include <string>

#include "runtime/system/lcm_process.h"
#include "runtime/view/view_source.h"

namespace hmpc {

class LiveFeed : public ViewSource {
 public:
  /// Subscribes to the state, status and policy channels of `url` (ResolveLcmUrl) and starts receiving. Null and
  /// why when LCM cannot start.
  static std::unique_ptr<LiveFeed> Open(const std::string& url, std::string* error);
  ~LiveFeed() override;  ///< stops receiving before the messages it holds go

  void Read(LiveSnapshot* snapshot, bool with_policy) override;
  int64_t Send(lcmt_operator_command command) override;
  std::string Where() const override { return url_; }

 private:
  LiveFeed() = default;
  void OnState(const lcm::ReceiveBuffer* rbuf, const std::string&);
  void OnStatus(const lcm::ReceiveBuffer* rbuf, const std::string&);
  void OnPolicy(const lcm::ReceiveBuffer* rbuf, const std::string&);
  void OnTruth(const lcm::ReceiveBuffer* rbuf, const std::string&);
  // Decodes a message into the newest of its kind and counts it (a malformed one is dropped).
  template <typename T>
  void Store(const lcm::ReceiveBuffer* rbuf, T LiveSnapshot::*newest, long LiveSnapshot::*count);

  std::string url_;
  std::unique_ptr<LcmEndpoint> endpoint_;
  std::mutex mutex_;
  LiveSnapshot latest_;
  // The newest true states, to pair the state of an estimate with the truth of its time.
  std::array<lcmt_robot_state, 64> truths_{};
  long truth_count_ = 0;
  int64_t last_id_ = 0;
};

}  // namespace hmpc
