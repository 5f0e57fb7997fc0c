// Operator commands due at times of a run (a scenario's `commands:`), submitted to an agent as the run's time
// passes them: by the closed loop, the planner process and replay alike.
#pragma once

#include <algorithm>
#include <vector>

#include "runtime/agent/agent_command.h"
#include "runtime/agent/mpc_agent.h"

namespace hmpc {

class CommandSchedule {
 public:
  /// `commands`' times count from `start` (state time); equal times keep their order.
  CommandSchedule(std::vector<ScheduledCommand> commands, double start)
      : commands_(std::move(commands)), start_(start) {
    std::stable_sort(commands_.begin(), commands_.end(),
                     [](const ScheduledCommand& a, const ScheduledCommand& b) { return a.time < b.time; });
  }

  /// Submits every command due by state time `now` (within `slack` seconds) that was not submitted yet.
  void SubmitDue(double now, MpcAgent& agent, double slack = 5e-4) {
    for (; next_ < commands_.size() && start_ + commands_[next_].time <= now + slack; next_++) {
      agent.Submit(commands_[next_].command);
    }
  }

 private:
  std::vector<ScheduledCommand> commands_;
  double start_;
  size_t next_ = 0;
};

}  // namespace hmpc
