#include "runtime/sim/closed_loop.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "runtime/agent/command_schedule.h"
#include "runtime/util/triple_buffer.h"

namespace hmpc {
namespace {

using Clock = std::chrono::steady_clock;

// Shared by both modes: one 1 kHz tick of the robot under the newest policy.
class Ticker {
 public:
  Ticker(MpcAgent& agent, SimulatedRobot& robot, const ClosedLoopOptions& options, ClosedLoopResult* result)
      : agent_(agent), robot_(robot), options_(options), result_(result), ctrl_(robot.model()->nu, 0.0) {
    state_.Allocate(robot.model());
    result_->min_torso_height = robot.TorsoHeight();
  }

  void Tick() {
    ReadState();
    agent_.PublishState(state_);
    agent_.ComputeControl(state_, ctrl_.data());
    robot_.Step(ctrl_.data());
    const double h = robot_.TorsoHeight();
    result_->min_torso_height = std::min(result_->min_torso_height, h);
    up_ = up_ || h >= options_.fall_height;
    if (up_ && h < options_.fall_height) result_->fell = true;
    if (robot_.Diverged()) result_->diverged = true;
    if (options_.observer) options_.observer(robot_.data());
  }

  void PublishOnly() {
    ReadState();
    agent_.PublishState(state_);
  }

 private:
  void ReadState() {
    EstimatedState* estimated = options_.estimated_state;
    if (estimated != nullptr && !estimated->shadow()) {
      estimated->Read(robot_, &state_);
      return;
    }
    robot_.ReadState(&state_);
    if (estimated != nullptr) {
      if (shadow_state_.qpos.empty()) shadow_state_.Allocate(robot_.model());
      estimated->Read(robot_, &shadow_state_);
    }
  }

  MpcAgent& agent_;
  SimulatedRobot& robot_;
  const ClosedLoopOptions& options_;
  ClosedLoopResult* result_;
  State state_;
  State shadow_state_;  // the estimate beside the truth (EstimationSetup::shadow)
  std::vector<double> ctrl_;
  bool up_ = false;
};

void Report(MpcAgent& agent, double sim_time, double torso_height, int iterations,
            const std::function<void(const ClosedLoopProgress&)>& progress) {
  if (!progress) return;
  const IterationRecord last = agent.LastIteration();
  ClosedLoopProgress p;
  p.sim_time = sim_time;
  p.cost = last.report.cost_after;
  p.iteration_ms = last.report.total_ms;
  p.mu = last.report.mu;
  p.alpha = last.report.alpha;
  p.policy_lag_ms = 1000 * agent.LastPolicyLag();
  p.torso_height = torso_height;
  p.iterations = iterations;
  p.active_cost = agent.library().costs[agent.active_cost()].name;
  progress(p);
}

}  // namespace

ClosedLoopResult RunClosedLoop(MpcAgent& agent, SimulatedRobot& robot, const ClosedLoopOptions& options,
                               const std::function<void(const ClosedLoopProgress&)>& progress) {
  ClosedLoopResult result;
  Ticker ticker(agent, robot, options, &result);
  const double dt = robot.model()->opt.timestep;

  // The operator's commands; those at the start go in before the warm-up.
  CommandSchedule commands(options.commands, robot.time());
  commands.SubmitDue(robot.time(), agent);

  if (options.estimated_state != nullptr) options.estimated_state->Calibrate(robot);
  // Warm-up: plan from the initial state while the robot waits, so the first policy is a good one and every
  // buffer of the hot path has been touched.
  ticker.PublishOnly();
  for (int i = 0; i < options.warmup_iterations; i++) {
    agent.PlanIteration();
    agent.PublishPolicy();
  }
  agent.TakeIterationRecords();  // the warm-up's
  const long warmup_iterations = agent.iteration_count();
  // The loop's iteration records, taken from the agent as they come so that it keeps few.
  std::vector<IterationRecord> records;
  const auto collect = [&] {
    const std::vector<IterationRecord> taken = agent.TakeIterationRecords();
    records.insert(records.end(), taken.begin(), taken.end());
  };
  // The clock starts with the closed loop: the real-time factor does not count the warm-up.
  const auto wall_start = Clock::now();
  double next_report = robot.time() + options.progress_interval;
  const double end = robot.time() + options.seconds;

  const auto stop_requested = [&options] { return options.stop && options.stop->load(std::memory_order_relaxed); };
  if (options.mode == ClosedLoopOptions::Mode::kLockstep) {
    int iterations = 0;
    while (robot.time() < end - 0.5 * dt && !result.diverged && !stop_requested()) {
      // The robot's time advances with the planner's iterations here, so a paused planner holds it (a run on
      // the wall clock goes on under the last policy, as a robot would).
      if (agent.paused()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        continue;
      }
      ticker.PublishOnly();
      commands.SubmitDue(robot.time(), agent);
      agent.PlanIteration();
      iterations++;
      // The robot runs on the old policy for the planning time, then the new policy takes over.
      const double plan_time =
          options.measured_plan_time ? agent.LastIteration().report.total_ms / 1000 : options.lockstep_plan_time;
      const int ticks = std::max(1, static_cast<int>(std::lround(plan_time / dt)));
      for (int k = 0; k < ticks && robot.time() < end - 0.5 * dt && !stop_requested(); k++) {
        ticker.Tick();
        if (robot.time() >= next_report - 0.5 * dt) {
          Report(agent, robot.time(), robot.TorsoHeight(), iterations, progress);
          collect();
          next_report += options.progress_interval;
        }
      }
      agent.PublishPolicy();
    }
  } else {
    // The 1 kHz loop runs on a thread of its own and never locks or allocates: it hands a progress sample to
    // this thread through a triple buffer once per interval, and this thread does the reporting.
    struct Sample {
      double sim_time = 0;
      double torso_height = 0;
      bool done = false;
    };
    TripleBuffer<Sample> samples{Sample()};
    std::atomic<double> now{robot.time()};  // the robot's time, for the commands due (lock-free)
    agent.StartPlanningThread();
    std::thread policy_thread([&] {
      const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dt));
      auto next = Clock::now();
      while (robot.time() < end - 0.5 * dt && !result.diverged && !stop_requested()) {
        ticker.Tick();
        now.store(robot.time(), std::memory_order_relaxed);
        if (robot.time() >= next_report - 0.5 * dt) {
          samples.write_buffer() = Sample{robot.time(), robot.TorsoHeight(), false};
          samples.Publish();
          next_report += options.progress_interval;
        }
        next += period;
        std::this_thread::sleep_until(next);
      }
      samples.write_buffer() = Sample{robot.time(), robot.TorsoHeight(), true};
      samples.Publish();
    });
    for (bool done = false; !done;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      commands.SubmitDue(now.load(std::memory_order_relaxed), agent);
      if (!samples.Fetch()) continue;
      const Sample& sample = samples.read_buffer();
      done = sample.done;
      if (!done) {
        Report(agent, sample.sim_time, sample.torso_height,
               static_cast<int>(agent.iteration_count() - warmup_iterations), progress);
        collect();
      }
    }
    policy_thread.join();
    agent.StopPlanningThread();
  }

  result.wall_seconds = std::chrono::duration<double>(Clock::now() - wall_start).count();
  result.stopped = stop_requested() && robot.time() < end - 0.5 * dt;
  result.sim_seconds = options.seconds - std::max(0.0, end - robot.time());
  collect();
  for (size_t i = 0; i < records.size(); i++) {
    const IterationReport& r = records[i].report;
    result.iteration_ms.push_back(r.total_ms);
    result.rollout_ms.push_back(r.rollout_ms);
    result.derivatives_ms.push_back(r.derivatives_ms);
    result.backward_ms.push_back(r.backward_ms);
    result.line_search_ms.push_back(r.line_search_ms);
    result.plan_time.push_back(records[i].plan_time);
    result.cost_index.push_back(records[i].cost_index);
    result.planned_cost.push_back(r.cost_after);
  }
  result.iterations = static_cast<int>(result.iteration_ms.size());
  result.non_finite_iterations = agent.non_finite_count();
  if (result.non_finite_iterations > 0) {
    result.diverged = true;
    result.non_finite = agent.FirstNonFinite();
  }
  const std::vector<double> lags = agent.PolicyLags();
  // The warm-up's policies were taken up before the clock started; skip them.
  for (size_t i = std::min(lags.size(), static_cast<size_t>(1)); i < lags.size(); i++) {
    result.policy_lag_ms.push_back(1000 * lags[i]);
  }
  return result;
}

}  // namespace hmpc
