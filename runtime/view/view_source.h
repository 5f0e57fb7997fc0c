// What the operator's window watches and commands: a running system, over LCM (LiveFeed: `hmpc view`) or in
// the same process (RunFeed: `hmpc run SCENARIO --view`). The window reads the newest messages from its own
// thread and sends the operator's commands back; neither call runs on the 1 kHz path.
#pragma once

#include <cstdint>
#include <string>

#include "hmpc/lcmt_operator_command.hpp"
#include "hmpc/lcmt_planner_status.hpp"
#include "hmpc/lcmt_policy.hpp"
#include "hmpc/lcmt_robot_state.hpp"

namespace hmpc {

/// The newest of each message, and how many of each arrived (a count that grows tells the reader it is new).
struct LiveSnapshot {
  lcmt_robot_state state{};    // generated LCM types leave members unset
  lcmt_planner_status status{};
  lcmt_policy policy{};
  /// The simulator's true state (HMPC_TRUTH), on the bus when the system runs on the estimate (`hmpc up
  /// --estimate`): for evaluation only, drawn beside the estimate. The one of `state`'s robot time when it came
  /// (`truth_paired`), else the newest.
  lcmt_robot_state truth{};
  bool truth_paired = false;
  long states = 0, statuses = 0, policies = 0, truths = 0;
};

class ViewSource {
 public:
  virtual ~ViewSource() = default;

  /// A copy of the newest messages. The policy (about 150 kB over LCM) is copied only when `with_policy` and a
  /// new one came since `snapshot->policies`.
  virtual void Read(LiveSnapshot* snapshot, bool with_policy) = 0;

  /// Sends `command` with a fresh id (returned), as `hmpc op` does; the planner answers in its status
  /// (command_id, command_accepted, command_message).
  virtual int64_t Send(lcmt_operator_command command) = 0;

  /// Where the source is, for the window's messages ("udpm://..." or "this run").
  virtual std::string Where() const = 0;
};

}  // namespace hmpc
