// What every process of the LCM system does around its own work: open LCM (or take the instance it shares with
// the other components of `hmpc up --in-process`), handle its messages on a thread of its own, unsubscribe at the
// end, and stop when asked.
#pragma once

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace hmpc {

/// When a process should stop: once SIGINT or SIGTERM arrived (InstallStopSignals), or once its owner asked
/// (`hmpc up --in-process` stops the planner and the controller after the robot's run).
class StopToken {
 public:
  /// Signals only.
  StopToken() = default;
  /// Signals, or `owner` set.
  explicit StopToken(const std::atomic<bool>* owner) : owner_(owner) {}
  bool stop_requested() const;

 private:
  const std::atomic<bool>* owner_ = nullptr;
};

/// Installs the handlers that set every StopToken's signal flag (once per process; idempotent).
void InstallStopSignals();

/// One process's LCM.
class LcmEndpoint {
 public:
  /// `shared` when not null (its owner handles the messages); else an instance of its own for `url`
  /// (ResolveLcmUrl), with the stop signals installed. Null, with a clear error, when LCM cannot start.
  static std::unique_ptr<LcmEndpoint> Open(lcm::LCM* shared, const std::string& url, std::string* error);
  ~LcmEndpoint();
  LcmEndpoint(const LcmEndpoint&) = delete;
  LcmEndpoint& operator=(const LcmEndpoint&) = delete;

  lcm::LCM& lcm() { return *lcm_; }
  bool shared() const { return !owned_; }

  /// Subscribes `handler`'s `method` to `channel`, until this endpoint ends. Subscribe before StartHandling.
  template <class Handler>
  void Subscribe(const std::string& channel,
                 void (Handler::*method)(const lcm::ReceiveBuffer*, const std::string&), Handler* handler) {
    subscriptions_.push_back(lcm_->subscribe(channel, method, handler));
  }

  /// With an instance of its own, handles its messages on a thread until this endpoint ends (the one thread
  /// that calls handle()); with a shared one, nothing (the owner does).
  void StartHandling();

 private:
  LcmEndpoint(lcm::LCM* lcm, std::unique_ptr<lcm::LCM> owned) : lcm_(lcm), owned_(std::move(owned)) {}

  lcm::LCM* lcm_;
  std::unique_ptr<lcm::LCM> owned_;
  std::vector<lcm::Subscription*> subscriptions_;
  std::atomic<bool> handling_{false};
  std::thread handler_;
};

}  // namespace hmpc
