// `hmpc sim`: the robot. MuJoCo physics at 1 kHz on the wall clock; publishes the robot state (or, with
// --sensors, its sensor readings and apart its true state) every step and applies the newest control it
// receives. Its model may differ from the planner's (--mass-scale, --friction-scale, --contact-timeconst) and it
// can be pushed.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hmpc/lcmt_control.hpp"
#include "hmpc/lcmt_estimator_status.hpp"
#include "hmpc/lcmt_heartbeat.hpp"
#include "hmpc/lcmt_planner_status.hpp"
#include "hmpc/lcmt_robot_state.hpp"
#include "hmpc/lcmt_sensors.hpp"
#include "runtime/cli/behavior_selection.h"
#include "runtime/cli/commands.h"
#include "runtime/cli/scenario_catalog.h"
#include "runtime/cli/usage_error.h"
#include "runtime/cli/robot_catalog.h"
#include "runtime/lcm/sensor_message.h"
#include "runtime/lcm/state_message.h"
#include "runtime/sim/robot_sensors.h"
#include "runtime/sim/push.h"
#include "runtime/sim/run_builder.h"
#include "runtime/sim/run_constants.h"
#include "runtime/system/lcm_process.h"
#include "runtime/system/lcm_transport.h"
#include "runtime/util/statistics.h"

#include <unistd.h>

namespace hmpc {
namespace {

using Clock = std::chrono::steady_clock;

// The newest control, written by the LCM thread, read by the physics loop.
class ControlInbox {
 public:
  explicit ControlInbox(int nu) : ctrl_(nu, 0.0), latency_us_() {}

  void OnControl(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    lcmt_control msg{};  // generated LCM types leave members unset
    if (!Decode(rbuf, &msg)) {
      malformed_++;
      return;
    }
    bool finite = true;
    for (double u : msg.ctrl) finite = finite && std::isfinite(u);
    std::lock_guard<std::mutex> lock(mutex_);
    if (msg.nu != static_cast<int>(ctrl_.size()) || !finite) {
      refused_++;
      return;
    }
    ctrl_ = msg.ctrl;
    answered_ = std::max(answered_, msg.state_sequence);
    received_++;
    last_arrival_ = Clock::now();
    fallback_ = msg.mode == lcmt_control::MODE_FALLBACK;
    policy_seen_ = policy_seen_ || !fallback_;
    // Latency from this state's publication to the control that answers it.
    const auto sent = sent_.Find(msg.state_sequence);
    if (latency_us_.size() > 120000) latency_us_.erase(latency_us_.begin(), latency_us_.begin() + 60000);
    if (sent != -1) latency_us_.push_back(std::chrono::duration<double, std::micro>(last_arrival_ - sent_times_[sent]).count());
  }

  // The control to apply now: the newest, or zeros when none came for `timeout`.
  void Current(double* ctrl, std::chrono::duration<double> timeout) {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool fresh = received_ > 0 && Clock::now() - last_arrival_ < timeout;
    for (size_t i = 0; i < ctrl_.size(); i++) ctrl[i] = fresh ? ctrl_[i] : 0.0;
    stale_ticks_ += fresh ? 0 : 1;
  }

  void Sent(int64_t sequence) {
    std::lock_guard<std::mutex> lock(mutex_);
    sent_.Put(sequence);
    sent_times_[sent_.Index(sequence)] = Clock::now();
  }

  bool policy_seen() {
    std::lock_guard<std::mutex> lock(mutex_);
    return policy_seen_;
  }
  int64_t answered() {
    std::lock_guard<std::mutex> lock(mutex_);
    return answered_;
  }

  // The planner's status tells how far planning has got (lockstep).
  void OnStatus(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    lcmt_planner_status status{};  // generated LCM types leave members unset
    if (!Decode(rbuf, &status)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    plan_time_ = std::max(plan_time_, status.plan_time);
  }
  double plan_time() {
    std::lock_guard<std::mutex> lock(mutex_);
    return plan_time_;
  }

  // The estimator says when it has calibrated (the harness's clock stops then).
  void OnEstimator(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    lcmt_estimator_status status{};  // generated LCM types leave members unset
    if (!Decode(rbuf, &status)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    estimator_calibrated_ = estimator_calibrated_ || status.calibrated;
  }
  bool estimator_calibrated() {
    std::lock_guard<std::mutex> lock(mutex_);
    return estimator_calibrated_;
  }

  struct Counts {
    long received, malformed, refused, stale_ticks;
    bool fallback;
    std::vector<double> latency_us;
  };
  Counts Take() {
    std::lock_guard<std::mutex> lock(mutex_);
    Counts c{received_, malformed_, refused_, stale_ticks_, fallback_, latency_us_};
    return c;
  }

 private:
  // The send times of the last states, by sequence.
  struct Ring {
    static constexpr int kSize = 256;
    int64_t sequence[kSize] = {};
    void Put(int64_t s) { sequence[s % kSize] = s; }
    int Index(int64_t s) const { return static_cast<int>(s % kSize); }
    int Find(int64_t s) const { return s > 0 && sequence[s % kSize] == s ? static_cast<int>(s % kSize) : -1; }
  };
  std::mutex mutex_;
  std::vector<double> ctrl_;
  Ring sent_;
  Clock::time_point sent_times_[Ring::kSize];
  std::vector<double> latency_us_;
  Clock::time_point last_arrival_;
  long received_ = 0, malformed_ = 0, refused_ = 0, stale_ticks_ = 0;
  bool fallback_ = false;
  bool policy_seen_ = false;
  bool estimator_calibrated_ = false;
  int64_t answered_ = 0;
  double plan_time_ = -1e300;
};

}  // namespace

int RunSim(const std::vector<std::string>& args, lcm::LCM* shared, const StopToken& stop) {
  ArgumentCursor cursor(args, "sim");
  double seconds = 0;
  unsigned seed = 0;
  std::string url, model_file, scenario_name = "stand";  // model_file empty: the behaviors' robot
  SimulationModelOptions model_options;
  std::vector<Push> pushes;
  bool default_pushes = false;
  double harness = 10;
  double lockstep = 0;  // seconds; 0: the wall clock
  bool with_sensors = false;  // publish sensor readings and, apart, the truth, instead of the state
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (a == "--seconds") {
      seconds = cursor.Number(a, 0, 1e7);
    } else if (a == "--seed") {
      seed = static_cast<unsigned>(cursor.Integer(a, 0, 1 << 30));
    } else if (a == "--url") {
      url = cursor.Value(a);
    } else if (a == "--model") {
      model_file = cursor.Value(a);
    } else if (a == "--scenario") {
      scenario_name = cursor.Value(a);
    } else if (a == "--mass-scale") {
      model_options.mass_scale = cursor.Number(a, 0.1, 10);
    } else if (a == "--friction-scale") {
      model_options.friction_scale = cursor.Number(a, 0.01, 10);
    } else if (a == "--contact-timeconst") {
      model_options.contact_timeconst = cursor.Number(a, 0.002, 1);
    } else if (a == "--push") {
      Push p;
      std::string why;
      if (!ParsePush(cursor.Value(a), &p, &why)) throw UsageError("sim: " + why);
      pushes.push_back(p);
    } else if (a == "--pushes") {
      default_pushes = true;
    } else if (a == "--harness") {
      harness = cursor.Number(a, 0, 600);
    } else if (a == "--lockstep-plan-ms") {
      lockstep = cursor.Number(a, 1, 1000) / 1000;
    } else if (a == "--sensors") {
      with_sensors = true;
    } else {
      cursor.Unknown(a, {"--seconds", "--seed", "--url", "--model", "--scenario", "--mass-scale", "--friction-scale",
                         "--contact-timeconst", "--push", "--pushes", "--harness", "--lockstep-plan-ms", "--sensors"});
    }
  }
  std::string error;
  const std::optional<Scenario> scenario = FindScenario(scenario_name, &error);
  if (!scenario) throw UsageError("sim: " + error);
  const SelectedBehaviors behaviors = SelectBehaviors(scenario->behavior, "", &error);
  if (!behaviors.library) {
    std::fprintf(stderr, "hmpc sim: error: %s\n", error.c_str());
    return 1;
  }
  // The robot alone, placed as the scenario starts it. --pushes adds the scenario's pushes (its periodic ones,
  // or the standing scenario's schedule where it has none) to those --push gives.
  RunRequest request;
  request.with_agent = false;
  request.seed = seed;
  request.robot_model = model_file;
  request.simulation_model = model_options;
  if (default_pushes) {
    Scenario pushed = *scenario;
    if (!pushed.periodic_pushes) pushed.periodic_pushes = PeriodicPushes();
    std::vector<Push> all = pushed.PushesFor(seconds > 0 ? seconds : 3600, seed);
    all.insert(all.end(), pushes.begin(), pushes.end());
    pushes = all;
  }
  request.pushes = pushes;
  std::unique_ptr<Run> run = BuildRun(*scenario, *behaviors.library, request, &error);
  if (!run) {
    std::fprintf(stderr, "hmpc sim: error: %s\n", error.c_str());
    return 1;
  }
  SimulatedRobot& robot = *run->system->robot;
  const std::string& path = run->system->robot_path;
  const mjModel* m = robot.model();
  mjData* d = robot.mutable_data();
  // The robot's sensors, as its description declares them (the seed's set by default), drawn by the seed.
  const RobotDescription* description =
      FindRobotDescription(model_file.empty() ? behaviors.library->robot_model : model_file);
  const SensorSpec sensor_spec = description != nullptr ? description->sensors : SensorSpec();
  RobotSensors sensors(m, sensor_spec, seed);
  if (with_sensors && !sensors.ok()) {
    std::fprintf(stderr, "hmpc sim: error: %s\n", sensors.why().c_str());
    return 1;
  }

  std::unique_ptr<LcmEndpoint> endpoint = LcmEndpoint::Open(shared, url, &error);
  if (!endpoint) {
    std::fprintf(stderr, "hmpc sim: error: %s\n", error.c_str());
    return 1;
  }
  lcm::LCM* lcm = &endpoint->lcm();
  ControlInbox inbox(m->nu);
  int64_t sequence = 0;
  endpoint->Subscribe(kControlChannel, &ControlInbox::OnControl, &inbox);
  endpoint->Subscribe(kStatusChannel, &ControlInbox::OnStatus, &inbox);
  if (with_sensors) endpoint->Subscribe(kEstimatorChannel, &ControlInbox::OnEstimator, &inbox);
  endpoint->StartHandling();

  std::printf("hmpc sim: %s, 1 kHz %s, %s, seed %u, mass x%g, friction x%g, %zu ground patches%s; publishes %s\n",
              path.c_str(),
              lockstep > 0 ? ("in lockstep (" + std::to_string(lockstep * 1000).substr(0, 4) + " ms planning time)").c_str()
                           : "on the wall clock",
              scenario->start == Scenario::Start::kStanding ? "standing" : "lying", seed, model_options.mass_scale,
              model_options.friction_scale, scenario->ground_patches.size(), seconds > 0 ? "" : ", until stopped",
              with_sensors ? "its sensor readings (HMPC_SENSORS) and, for evaluation, its true state (HMPC_TRUTH)"
                           : "its true state (HMPC_STATE)");
  std::fflush(stdout);
  lcmt_robot_state state_msg{};  // generated LCM types leave members unset
  lcmt_sensors sensor_msg{};     // generated LCM types leave members unset
  SensorReading reading;
  // The harness: like a real robot hung on its crane until the controller is ready, the physics waits until a
  // control computed from a policy arrives, for at most --harness seconds. The state is published and time
  // stands still. With --sensors the robot's clock runs until the estimator says it has calibrated (on the
  // readings of the held, still robot: no velocity, no acceleration), and the pushes are put off by that time;
  // then it stands still too, the readings repeating their time, so that the planner's warm-up and the cost
  // machine's timed transitions see no time pass while the robot hangs, as on the true state.
  {
    int64_t waiting_sequence = 0;
    UniqueData held(mj_makeData(m));
    const auto give_up = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(harness));
    auto next_reading = Clock::now();
    while (!stop.stop_requested() && !inbox.policy_seen() && Clock::now() < give_up) {
      if (with_sensors) {
        mj_copyData(held.get(), m, d);
        std::fill(held->qvel, held->qvel + m->nv, 0.0);
        mj_forward(m, held.get());
        std::fill(held->qacc, held->qacc + m->nv, 0.0);
        sensors.Read(m, held.get(), &reading);
        FillSensorMessage(reading, true, ++waiting_sequence, NowMicros(), &sensor_msg);
        lcm->publish(kSensorsChannel, &sensor_msg);
        FillStateMessage(m, held.get(), waiting_sequence, NowMicros(), &state_msg);
        lcm->publish(kTruthChannel, &state_msg);
        if (!inbox.estimator_calibrated()) d->time += m->opt.timestep;
        next_reading += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(m->opt.timestep));
        std::this_thread::sleep_until(next_reading);
        continue;
      }
      mj_forward(m, d);
      FillStateMessage(m, d, ++waiting_sequence, NowMicros(), &state_msg);
      lcm->publish(kStateChannel, &state_msg);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (with_sensors && d->time > 0) {
      std::vector<Push> later = run->pushes;
      for (Push& p : later) p.time += d->time;
      robot.SetPushes(later);
    }
    std::printf("hmpc sim: %s after %.2f s in the harness\n",
                inbox.policy_seen() ? "released: the controller follows a policy" : "released without a policy",
                harness - std::chrono::duration<double>(give_up - Clock::now()).count());
    std::fflush(stdout);
    sequence = waiting_sequence;
  }
  lcmt_heartbeat heartbeat{};  // generated LCM types leave members unset
  heartbeat.process = "sim";
  heartbeat.pid = static_cast<int32_t>(getpid());
  std::vector<double> ctrl(m->nu, 0.0);
  const double dt = m->opt.timestep;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dt));
  const double start = d->time;
  auto next = Clock::now();
  double next_report = start + 1;
  bool up = false, fell = false;
  double lowest = robot.TorsoHeight();
  bool stalled = false;
  while (!stop.stop_requested() && (seconds <= 0 || d->time - start < seconds - 0.5 * dt)) {
    if (lockstep > 0) {
      // Lockstep: time advances only when the controller has answered the last state, and the planner has
      // planned from a state at most `lockstep` old, whatever the load of the machine.
      const auto give_up = Clock::now() + std::chrono::seconds(10);
      while (!stop.stop_requested() && (inbox.answered() < sequence || inbox.plan_time() < d->time - lockstep - 0.5 * dt)) {
        if (Clock::now() > give_up) {
          stalled = true;
          break;
        }
        std::this_thread::sleep_for(std::chrono::microseconds(100));
      }
      if (stalled) {
        std::printf("hmpc sim: lockstep stalled at t=%.3f s: no %s for 10 s (are the planner and the controller running?)\n",
                    d->time, inbox.answered() < sequence ? "control" : "new plan");
        break;
      }
    }
    // On the wall clock a control older than 50 ms is no control (zeros); in lockstep the answer to this very
    // state has come (the wait above), however long the planner took.
    inbox.Current(ctrl.data(), lockstep > 0 ? std::chrono::duration<double>(3600) : std::chrono::duration<double>(0.05));
    robot.Step(ctrl.data());
    if (with_sensors) {
      sensors.Read(m, d, &reading);
      FillSensorMessage(reading, false, ++sequence, NowMicros(), &sensor_msg);
      inbox.Sent(sequence);
      lcm->publish(kSensorsChannel, &sensor_msg);
      FillStateMessage(m, d, sequence, NowMicros(), &state_msg);
      lcm->publish(kTruthChannel, &state_msg);
    } else {
      FillStateMessage(m, d, ++sequence, NowMicros(), &state_msg);
      inbox.Sent(sequence);
      lcm->publish(kStateChannel, &state_msg);
    }
    const double h = robot.TorsoHeight();
    lowest = std::min(lowest, h);
    up = up || h >= kFallHeight;
    if (up && h < kFallHeight && !fell) {
      fell = true;
      std::printf("hmpc sim: t=%.2f s  FELL (torso %.3f m)\n", d->time, h);
    }
    if (d->time >= next_report - 0.5 * dt) {
      next_report += 1;
      const ControlInbox::Counts c = inbox.Take();
      char status[200];
      std::snprintf(status, sizeof(status), "t=%.1f s torso=%.3f m controls=%ld%s latency median=%.0f us", d->time, h,
                    c.received, c.fallback ? " (controller in fallback)" : "", Median(c.latency_us));
      heartbeat.utime = NowMicros();
      heartbeat.sequence++;
      heartbeat.status = status;
      lcm->publish(kHeartbeatChannel, &heartbeat);
      std::printf("hmpc sim: %s; malformed %ld, refused %ld, ticks without control %ld\n", status, c.malformed,
                  c.refused, c.stale_ticks);
      std::fflush(stdout);
    }
    if (lockstep <= 0) {
      next += period;
      std::this_thread::sleep_until(next);
    }
  }
  endpoint.reset();  // no handler runs after this
  const ControlInbox::Counts c = inbox.Take();
  std::printf("hmpc sim: %s after %.2f s: lowest torso %.3f m, %ld controls (%ld malformed, %ld refused), "
              "state-to-control latency median %.0f us p90 %.0f us\n",
              fell ? "FELL" : "did not fall", d->time - start, lowest, c.received, c.malformed, c.refused,
              Median(c.latency_us), Quantile(c.latency_us, 0.9));
  if (stalled) return 1;
  return fell ? 3 : 0;
}

int SimCommand(const std::vector<std::string>& args) { return RunSim(args, nullptr, StopToken()); }

}  // namespace hmpc
