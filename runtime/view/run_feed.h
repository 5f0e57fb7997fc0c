// What `hmpc run SCENARIO --view` shows: the closed loop of this process, watched without LCM. The robot's
// state comes from the 1 kHz loop through a triple buffer (no lock, no allocation there); the planner's status
// and its newest plan are read from the agent on the window's thread; the operator's commands go to the agent
// as the planner process hands them on, and pause and resume pause the agent.
#pragma once

#include <mujoco/mujoco.h>

#include <atomic>
#include <string>
#include <vector>

#include "runtime/agent/mpc_agent.h"
#include "runtime/model/robot_models.h"
#include "runtime/sim/estimated_state.h"
#include "runtime/util/triple_buffer.h"
#include "runtime/view/view_source.h"

namespace hmpc {

class RunFeed : public ViewSource {
 public:
  /// Watches `agent` (which must outlive the feed, and is asked to keep a copy of its policies) driving the
  /// robot `robot_model` in the run of `scenario`, planned with `contacts`. `estimated` (null on the true
  /// state, else outliving the feed): the run is on the estimate, which the window then shows as the robot,
  /// with the simulator's truth beside it, as `hmpc view` does on `hmpc up --estimate`.
  RunFeed(MpcAgent& agent, const mjModel* robot_model, std::string scenario, PlanningContacts contacts,
          const EstimatedState* estimated = nullptr);

  /// The robot's state after a physics step; on the 1 kHz thread: it neither locks nor allocates. On the
  /// estimate, the state the planner and the controller last had (of the step before) and the truth of its time.
  void Record(const mjData* d);

  /// Read and Send are the window thread's (one thread).
  void Read(LiveSnapshot* snapshot, bool with_policy) override;
  int64_t Send(lcmt_operator_command command) override;
  std::string Where() const override { return "this run"; }

 private:
  struct StateSample {
    double time = 0;
    std::vector<double> qpos, qvel, act;
    bool has_truth = false;  // on the estimate: the truth of `time` beside it
    std::vector<double> truth_qpos, truth_qvel;
  };
  void FillStatus();

  MpcAgent& agent_;
  const mjModel* robot_model_;
  TripleBuffer<StateSample> states_;
  std::atomic<long> recorded_{0};
  // On the estimate (the 1 kHz thread's): the estimate, and the truth of the last step, whose time it has.
  const EstimatedState* estimated_;
  State estimate_;
  double truth_time_ = -1;
  std::vector<double> truth_qpos_, truth_qvel_;
  lcmt_robot_state truth_{};  // the window thread's
  long truths_read_ = 0;

  // The window thread's.
  lcmt_robot_state state_{};  // generated LCM types leave members unset
  lcmt_planner_status status_{};
  long states_read_ = 0, statuses_ = 0;
  long iterations_seen_ = -1, results_seen_ = 0;
  bool paused_seen_ = false;
  LinearFeedbackPolicy policy_;
  State policy_from_;
  lcmt_policy policy_message_{};
  long policies_ = 0;
  int64_t last_id_ = 0;
  // Pause and resume, answered by the feed itself (the agent has no id for them): id and message.
  bool local_answer_ = false, local_accepted_ = false;
  int64_t local_id_ = 0;
  std::string local_message_;
};

}  // namespace hmpc
