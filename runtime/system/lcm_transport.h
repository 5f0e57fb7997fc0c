// What every process of the LCM system shares: channel names, opening LCM with a clear error, decoding with
// the malformed counted rather than printed, and the wall clock.
#pragma once

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

namespace hmpc {

constexpr const char* kStateChannel = "HMPC_STATE";
constexpr const char* kControlChannel = "HMPC_CONTROL";
constexpr const char* kPolicyChannel = "HMPC_POLICY";
constexpr const char* kStatusChannel = "HMPC_STATUS";
constexpr const char* kCommandChannel = "HMPC_COMMAND";
constexpr const char* kHeartbeatChannel = "HMPC_HEARTBEAT";
constexpr const char* kSensorsChannel = "HMPC_SENSORS";
constexpr const char* kTruthChannel = "HMPC_TRUTH";
constexpr const char* kEstimatorChannel = "HMPC_ESTIMATOR";

/// The project's default: multicast that never leaves the machine (ttl=0). $LCM_DEFAULT_URL overrides it.
constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

/// The URL to use: `url` when not empty, else $LCM_DEFAULT_URL, else kDefaultLcmUrl; with a large receive
/// buffer (policies are about 100 kB) when the URL is udpm and does not set one.
std::string ResolveLcmUrl(const std::string& url);

/// An LCM instance for `url`, or null with an error that says what to do (no multicast route, and how to add
/// one or run in a namespace with scripts/netns-run.sh).
std::unique_ptr<lcm::LCM> OpenLcm(const std::string& url, std::string* error);

/// Decodes a message of type T, accepting it only when the decode consumes exactly the bytes received.
template <typename T>
bool Decode(const lcm::ReceiveBuffer* rbuf, T* msg) {
  if (rbuf->data_size > 64 * 1024 * 1024) return false;
  return msg->decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) == static_cast<int>(rbuf->data_size);
}

/// Wall clock, microseconds since the epoch (LCM's utime).
int64_t NowMicros();

}  // namespace hmpc
