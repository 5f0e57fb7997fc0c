#include "runtime/cli/view_flags.h"

#include <sched.h>
#include <sys/resource.h>

#include <cstdlib>

#include "runtime/view/video.h"

namespace hmpc {

bool ParseViewFlag(const std::string& flag, ArgumentCursor& cursor, const std::string& prefix, ViewFlagValues* values) {
  OperatorWindowOptions& w = values->window;
  const std::string& command = cursor.command();
  if (flag == "--" + prefix + "size") {
    std::string why;
    if (!ParseVideoSize(cursor.Value(flag), &w.size, &why)) throw UsageError(command + ": " + flag + " " + why);
  } else if (flag == "--" + prefix + "fps") {
    w.fps = cursor.Number(flag, 1, 240);
  } else if (flag == "--" + prefix + "scale") {
    w.scale = cursor.Number(flag, 0.1, 1);
  } else if (prefix.empty() && flag == "--seconds") {
    w.seconds = cursor.Number(flag, 0.1, 1e6);
  } else if (flag == "--" + prefix + "screenshot") {
    // FILE.ppm@SECONDS: the window's pixels once it has been open that long.
    const std::string v = cursor.Value(flag);
    const size_t at = v.rfind('@');
    char* end = nullptr;
    const double t = at == std::string::npos ? -1 : std::strtod(v.c_str() + at + 1, &end);
    if (at == std::string::npos || at == 0 || !end || *end != '\0' || !(t >= 0)) {
      throw UsageError(command + ": " + flag + " expects FILE.ppm@SECONDS, got '" + v + "'");
    }
    w.screenshots.push_back({v.substr(0, at), t});
  } else if (flag == "--" + prefix + "print-layout") {
    w.print_layout = true;
  } else if (flag == "--" + prefix + "priority") {
    values->priority = cursor.Value(flag);
    if (values->priority != "idle" && values->priority != "low" && values->priority != "normal") {
      throw UsageError(command + ": " + flag + " expects idle, low or normal, got '" + values->priority + "'");
    }
  } else {
    return false;
  }
  return true;
}

std::vector<std::string> ViewFlags(const std::string& prefix) {
  std::vector<std::string> flags;
  for (const char* name : {"size", "fps", "scale", "screenshot", "print-layout", "priority"}) flags.push_back("--" + prefix + name);
  if (prefix.empty()) flags.push_back("--seconds");
  return flags;
}

void ApplyViewPriority(const std::string& priority) {
  // Both act on the calling thread only (Linux schedules threads), and the threads it starts inherit them.
  if (priority == "idle") {
    sched_param param{};
    sched_setscheduler(0, SCHED_IDLE, &param);
  } else if (priority == "low") {
    setpriority(PRIO_PROCESS, 0, 19);
  }
}

}  // namespace hmpc
