#include "runtime/system/lcm_transport.h"

#include <csignal>
#include <chrono>
#include <cstdlib>

namespace hmpc {

std::string ResolveLcmUrl(const std::string& url) {
  std::string resolved = url;
  if (resolved.empty()) {
    const char* env = std::getenv("LCM_DEFAULT_URL");
    resolved = env && *env ? env : kDefaultLcmUrl;
  }
  if (resolved.rfind("udpm://", 0) == 0 && resolved.find("recv_buf_size") == std::string::npos) {
    resolved += resolved.find('?') == std::string::npos ? "?" : "&";
    resolved += "recv_buf_size=4194304";
  }
  return resolved;
}

std::unique_ptr<lcm::LCM> OpenLcm(const std::string& url, std::string* error) {
  const std::string resolved = ResolveLcmUrl(url);
  auto lcm = std::make_unique<lcm::LCM>(resolved);
  if (!lcm->good()) {
    *error = "LCM cannot start on " + resolved +
             ". For udpm this usually means there is no multicast route: run the command inside a network "
             "namespace that has one (scripts/netns-run.sh COMMAND, which keeps everything on loopback), or add "
             "one with 'ip route add 224.0.0.0/4 dev lo' (as root), or give --url memq:// for one process";
    return nullptr;
  }
  return lcm;
}

int64_t NowMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace hmpc
