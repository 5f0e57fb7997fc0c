#include "runtime/scenario/scenario.h"

namespace hmpc {

std::vector<Push> Scenario::PushesFor(double run_seconds, unsigned seed) const {
  std::vector<Push> out = pushes;
  if (periodic_pushes) {
    const PeriodicPushes& p = *periodic_pushes;
    const std::vector<Push> periodic = PeriodicPushSchedule(run_seconds, p.every, p.force, p.duration, seed);
    out.insert(out.end(), periodic.begin(), periodic.end());
  }
  return out;
}

}  // namespace hmpc
