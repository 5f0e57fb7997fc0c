#include "runtime/sim/push.h"

#include <cmath>
#include <cstdlib>
#include <random>

namespace hmpc {
namespace {

bool ParseNumber(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && std::isfinite(*v);
}

}  // namespace

bool ParsePush(const std::string& text, Push* push, std::string* why) {
  const std::string form = "expected FORCE_N@TIME_S[:DURATION_S][:DX,DY], e.g. 150@2.0:0.1:0,1";
  const size_t at = text.find('@');
  if (at == std::string::npos) {
    *why = "push '" + text + "': " + form;
    return false;
  }
  Push p;
  if (!ParseNumber(text.substr(0, at), &p.force) || p.force < 0) {
    *why = "push '" + text + "': the force must be a non-negative number of newtons; " + form;
    return false;
  }
  std::vector<std::string> parts;
  size_t start = at + 1;
  for (;;) {
    const size_t colon = text.find(':', start);
    parts.push_back(text.substr(start, colon == std::string::npos ? std::string::npos : colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  if (parts.size() > 3 || !ParseNumber(parts[0], &p.time) || p.time < 0) {
    *why = "push '" + text + "': " + form;
    return false;
  }
  if (parts.size() >= 2 && (!ParseNumber(parts[1], &p.duration) || p.duration <= 0)) {
    *why = "push '" + text + "': the duration must be a positive number of seconds; " + form;
    return false;
  }
  if (parts.size() == 3) {
    const size_t comma = parts[2].find(',');
    if (comma == std::string::npos || !ParseNumber(parts[2].substr(0, comma), &p.dx) ||
        !ParseNumber(parts[2].substr(comma + 1), &p.dy) || (p.dx == 0 && p.dy == 0)) {
      *why = "push '" + text + "': the direction is two numbers DX,DY, not both zero; " + form;
      return false;
    }
  }
  *push = p;
  return true;
}

std::vector<Push> PeriodicPushSchedule(double seconds, double every, double force, double duration, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI);
  std::vector<Push> pushes;
  if (!(every > 0)) return pushes;
  for (double t = every; t + 0.5 < seconds; t += every) {
    Push p;
    p.force = force;
    p.time = t;
    p.duration = duration;
    const double a = angle(rng);
    p.dx = std::cos(a);
    p.dy = std::sin(a);
    pushes.push_back(p);
  }
  return pushes;
}

}  // namespace hmpc
