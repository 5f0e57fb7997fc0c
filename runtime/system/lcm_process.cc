#include "runtime/system/lcm_process.h"

#include <csignal>

#include "runtime/system/lcm_transport.h"

namespace hmpc {
namespace {

std::atomic<bool> g_signalled{false};
void OnStopSignal(int) { g_signalled.store(true); }

}  // namespace

bool StopToken::stop_requested() const { return g_signalled.load() || (owner_ && owner_->load()); }

void InstallStopSignals() {
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
}

std::unique_ptr<LcmEndpoint> LcmEndpoint::Open(lcm::LCM* shared, const std::string& url, std::string* error) {
  if (shared) return std::unique_ptr<LcmEndpoint>(new LcmEndpoint(shared, nullptr));
  std::unique_ptr<lcm::LCM> owned = OpenLcm(url, error);
  if (!owned) return nullptr;
  InstallStopSignals();
  lcm::LCM* raw = owned.get();
  return std::unique_ptr<LcmEndpoint>(new LcmEndpoint(raw, std::move(owned)));
}

void LcmEndpoint::StartHandling() {
  if (!owned_ || handling_.exchange(true)) return;
  handler_ = std::thread([this] {
    while (handling_.load()) lcm_->handleTimeout(20);
  });
}

LcmEndpoint::~LcmEndpoint() {
  handling_.store(false);
  if (handler_.joinable()) handler_.join();
  for (lcm::Subscription* s : subscriptions_) lcm_->unsubscribe(s);
}

}  // namespace hmpc
