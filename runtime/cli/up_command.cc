// `hmpc up`: the whole system as separate processes on this machine: sim, plan and control (and, with
// --estimate, the state estimator between the robot's sensors and the rest: inside the controller, or with
// --estimator process a process of its own), each this program with its subcommand. Prints a combined status line every second, stops every child cleanly at the end or on
// Ctrl-C, and exits non-zero if any child failed (3 when the robot fell).
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <chrono>
#include <memory>
#include <cstring>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hmpc/lcmt_heartbeat.hpp"
#include "hmpc/lcmt_planner_status.hpp"
#include "runtime/cli/behavior_selection.h"
#include "runtime/cli/commands.h"
#include "runtime/cli/planner_flags.h"
#include "runtime/cli/usage_error.h"
#include "runtime/cli/scenario_catalog.h"
#include "runtime/sim/run_constants.h"
#include "runtime/system/lcm_process.h"
#include "runtime/system/lcm_transport.h"

namespace hmpc {
namespace {

struct Child {
  std::string name;
  std::vector<std::string> args;
  pid_t pid = -1;
  int status = 0;
  bool exited = false;
  double cpu_seconds = 0;  // user + system, from wait4
};

// Records every message, lcm-logger's format (LCM's own LogFile), for hmpc spy --log and hmpc replay.
class Recorder {
 public:
  explicit Recorder(const std::string& path) : file_(path, "w") {}
  bool good() const { return file_.good(); }
  void OnMessage(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    lcm::LogEvent event;
    event.timestamp = rbuf->recv_utime;
    event.channel = channel;
    event.datalen = static_cast<int32_t>(rbuf->data_size);
    event.data = rbuf->data;
    std::lock_guard<std::mutex> lock(mutex_);
    file_.writeEvent(&event);
    count_++;
  }
  long count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }

 private:
  std::mutex mutex_;
  lcm::LogFile file_;
  long count_ = 0;
};

// The 1 kHz robot and controller must not wait for the planner, whose threads fill every core: the planner runs
// at a lower priority (nice 10). SCHED_FIFO for the other two is no alternative in a container whose real-time
// budget throttles them.
pid_t Spawn(const std::string& self, const std::vector<std::string>& args, int niceness) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  if (niceness != 0 && nice(niceness) == -1) std::perror("hmpc up: nice");
  std::vector<char*> argv;
  std::string program = self;
  argv.push_back(&program[0]);
  std::vector<std::string> copy = args;
  for (std::string& a : copy) argv.push_back(&a[0]);
  argv.push_back(nullptr);
  execv(self.c_str(), argv.data());
  std::perror("hmpc up: exec");
  _exit(127);
}

// The newest status and heartbeats, for the combined line.
class Monitor {
 public:
  void OnStatus(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    lcmt_planner_status s{};  // generated LCM types leave members unset
    if (!Decode(rbuf, &s)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    status_ = s;
    have_status_ = true;
  }
  void OnHeartbeat(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    lcmt_heartbeat h{};  // generated LCM types leave members unset
    if (!Decode(rbuf, &h)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    heartbeats_[h.process] = h.status;
  }
  std::string Line() {
    std::lock_guard<std::mutex> lock(mutex_);
    char plan[200] = "plan: no status yet";
    if (have_status_) {
      std::snprintf(plan, sizeof(plan), "plan: t=%.2f [%s] cost=%.3f iteration=%.1f ms lag=%.1f ms switches=%d",
                    status_.plan_time, status_.active_cost.c_str(), status_.cost, status_.iteration_ms,
                    status_.policy_lag_ms, status_.switch_count);
    }
    std::string line = std::string(plan) + " | sim: " + heartbeats_["sim"] + " | control: " + heartbeats_["control"];
    if (heartbeats_.count("estimate") != 0) line += " | estimate: " + heartbeats_["estimate"];
    return line;
  }

 private:
  std::mutex mutex_;
  lcmt_planner_status status_{};  // generated LCM types leave members unset
  bool have_status_ = false;
  std::map<std::string, std::string> heartbeats_;
};

std::string SelfPath() {
  char buffer[4096];
  const ssize_t n = readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  return n > 0 ? std::string(buffer, static_cast<size_t>(n)) : std::string("hmpc");
}

}  // namespace

// True when this process's network namespace has the loopback interface alone (as scripts/netns-run.sh makes
// it): then nothing outside the namespace hears its multicast. /proc/self/net/dev lists this namespace's.
bool OnlyLoopback() {
  std::FILE* f = std::fopen("/proc/self/net/dev", "r");
  if (!f) return false;
  char line[512];
  int interfaces = 0;
  bool other = false;
  while (std::fgets(line, sizeof(line), f)) {
    const char* colon = std::strchr(line, ':');
    if (!colon) continue;  // the two header lines
    const char* name = line;
    while (*name == ' ') name++;
    interfaces++;
    other = other || std::string(name, colon) != "lo";
  }
  std::fclose(f);
  return interfaces > 0 && !other;
}

// How to watch the running system from another terminal: the same URL, and, where hmpc up runs in a network
// namespace of its own (scripts/netns-run.sh), from inside that namespace.
void PrintHowToWatch(const std::string& url) {
  const bool separate = OnlyLoopback();
  const std::string url_flag = url == ResolveLcmUrl("") ? "" : " --url '" + url + "'";
  if (separate) {
    const std::string enter = "nsenter --target " + std::to_string(getpid()) + " --net" +
                              (getuid() == 0 && geteuid() == 0 ? "" : " --user --preserve-credentials");
    std::printf("hmpc up: on %s in network namespace of pid %d; watch it from another terminal with\n"
                "hmpc up:   %s %s spy%s      (or view, op status)\n",
                url.c_str(), static_cast<int>(getpid()), enter.c_str(), SelfPath().c_str(), url_flag.c_str());
  } else {
    std::printf("hmpc up: on %s; watch it from another terminal with %s spy%s (or view, op status)\n", url.c_str(),
                SelfPath().c_str(), url_flag.c_str());
  }
}

int UpCommand(const std::vector<std::string>& args) {
  ArgumentCursor cursor(args, "up");
  std::string scenario_name = "stand", url, seed = "0";
  double seconds = 10;
  std::vector<std::string> sim_extra, plan_extra;
  PlannerFlagValues planner_flags;
  bool lockstep = false, in_process = false;
  bool estimate = false;  // the estimator between the robot's sensors and the planner and controller
  bool estimator_process = false;  // the estimator as a process of its own, not inside the controller
  std::string log_path, behaviors_file, start_cost;
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (a == "--scenario") {
      scenario_name = cursor.Value(a);
    } else if (a == "--seconds") {
      seconds = cursor.Number(a, 0.1, 1e7);
    } else if (a == "--seed") {
      seed = std::to_string(cursor.Integer(a, 0, 1 << 30));
    } else if (a == "--url") {
      url = cursor.Value(a);
    } else if (a == "--pushes" ) {
      sim_extra.push_back(a);
    } else if (a == "--mass-scale" || a == "--friction-scale" || a == "--contact-timeconst") {
      sim_extra.push_back(a);
      sim_extra.push_back(cursor.Value(a));
    } else if (a == "--log") {
      log_path = cursor.Value(a);
    } else if (a == "--behaviors") {
      behaviors_file = cursor.Value(a);
    } else if (a == "--cost") {
      start_cost = cursor.Value(a);
    } else if (a == "--in-process") {
      in_process = true;
    } else if (a == "--lockstep") {
      lockstep = true;
    } else if (a == "--estimate") {
      estimate = true;
    } else if (a == "--true-state") {
      estimate = false;
    } else if (a == "--estimator") {
      const std::string where = cursor.Value(a);
      if (where != "control" && where != "process") {
        throw UsageError("up: --estimator: '" + where + "' is not a place for the estimator (valid: control, process)");
      }
      estimator_process = where == "process";
    } else if (planner_flags.Parse(a, cursor)) {
      continue;
    } else {
      std::vector<std::string> valid = PlannerFlags();
      valid.insert(valid.end(), {"--scenario", "--seconds", "--seed", "--url", "--pushes", "--mass-scale",
                                 "--friction-scale", "--contact-timeconst", "--lockstep", "--log", "--in-process",
                                 "--behaviors", "--cost", "--estimate", "--true-state", "--estimator"});
      cursor.Unknown(a, valid);
    }
  }
  // The planner process gets the planner's flags as given; it applies them over the scenario's settings.
  plan_extra = planner_flags.ToArguments();
  std::string error;
  const std::optional<Scenario> scenario = FindScenario(scenario_name, &error);
  if (!scenario) throw UsageError("up: " + error);
  // A user's own library (and the cost to start in) is the planner's: checked here, before any process starts.
  if (!behaviors_file.empty() || !start_cost.empty()) {
    const SelectedBehaviors behaviors = SelectBehaviors(scenario->behavior, behaviors_file, &error);
    if (!behaviors.library) {
      std::fprintf(stderr, "hmpc up: error: %s\n", error.c_str());
      return 1;
    }
    if (!start_cost.empty() && behaviors.library->CostIndex(start_cost) < 0) {
      std::string costs;
      for (const CostDefinition& c : behaviors.library->costs) costs += (costs.empty() ? "" : ", ") + c.name;
      throw UsageError("up: --cost: library '" + behaviors.library->name + "' has no cost '" + start_cost +
                       "' (valid: " + costs + ")");
    }
    if (!behaviors_file.empty()) plan_extra.insert(plan_extra.end(), {"--behaviors", behaviors_file});
    if (!start_cost.empty()) plan_extra.insert(plan_extra.end(), {"--cost", start_cost});
  }
  if (lockstep) {
    sim_extra.push_back("--lockstep-plan-ms");
    sim_extra.push_back(std::to_string(scenario->planning.lockstep_iteration.value_or(kDefaultLockstepIteration) * 1000));
  }
  if (estimate) sim_extra.push_back("--sensors");
  // In lockstep the robot, and with it its sensors, waits for each plan: silence is a fault only past a second.
  std::vector<std::string> estimate_args;
  if (lockstep) estimate_args = {"--silence-ms", "1000"};
  // By default the estimator runs inside the controller, which answers each reading on its estimate without an
  // LCM hop between them; --estimator process runs it as `hmpc estimate`, a process of its own.
  std::vector<std::string> control_args;
  if (estimate && !estimator_process) {
    control_args = {"--estimate"};
    control_args.insert(control_args.end(), estimate_args.begin(), estimate_args.end());
  }
  if (url.rfind("memq", 0) == 0 && !in_process) {
    throw UsageError("up: memq:// reaches one process only: give --in-process, or a udpm URL");
  }
  if (in_process) {
    if (!log_path.empty()) throw UsageError("up: --in-process does not record (no --log); run the processes for that");
    // The same three components, as threads on one LCM instance: memq:// by default, no network at all; with
    // --url (a udpm URL, inside a network namespace) what they say goes out too, so a spy can watch. One
    // thread handles the messages for all of them.
    std::unique_ptr<lcm::LCM> opened = url.empty() ? std::make_unique<lcm::LCM>("memq://") : OpenLcm(url, &error);
    if (!opened || !opened->good()) {
      std::fprintf(stderr, "hmpc up: error: %s\n", url.empty() ? "LCM cannot start on memq://" : error.c_str());
      return 1;
    }
    lcm::LCM& shared = *opened;
    if (!url.empty()) PrintHowToWatch(ResolveLcmUrl(url));
    InstallStopSignals();
    std::vector<std::string> sim_args = {"--scenario", scenario_name, "--seconds", std::to_string(seconds), "--seed", seed};
    sim_args.insert(sim_args.end(), sim_extra.begin(), sim_extra.end());
    std::vector<std::string> plan_args = {"--scenario", scenario_name};
    plan_args.insert(plan_args.end(), plan_extra.begin(), plan_extra.end());
    std::atomic<bool> handling{true};
    std::thread handler([&] {
      while (handling.load()) shared.handleTimeout(10);
    });
    int control_status = 0, plan_status = 0, estimate_status = 0;
    std::atomic<bool> robot_done{false};  // the planner and the controller stop once the robot's run ends
    const StopToken after_robot(&robot_done);
    std::thread estimator;
    if (estimate && estimator_process) {
      estimator = std::thread([&] { estimate_status = RunEstimate(estimate_args, &shared, after_robot); });
    }
    std::thread control([&] { control_status = RunControl(control_args, &shared, after_robot); });
    std::thread plan([&] { plan_status = RunPlan(plan_args, &shared, after_robot); });
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const int sim_status = RunSim(sim_args, &shared, StopToken());
    robot_done.store(true);
    plan.join();
    control.join();
    if (estimator.joinable()) estimator.join();
    handling.store(false);
    handler.join();
    const int result =
        control_status != 0 || plan_status != 0 || estimate_status != 0 || (sim_status != 0 && sim_status != 3)
            ? 1
            : sim_status;
    std::printf("hmpc up: %s\n", result == 0 ? "all components finished cleanly; the robot did not fall"
                                             : result == 3 ? "the robot fell" : "a component failed");
    return result;
  }
  std::unique_ptr<lcm::LCM> lcm = OpenLcm(url, &error);
  if (!lcm) {
    std::fprintf(stderr, "hmpc up: error: %s\n", error.c_str());
    return 1;
  }
  Monitor monitor;
  lcm->subscribe(kStatusChannel, &Monitor::OnStatus, &monitor);
  lcm->subscribe(kHeartbeatChannel, &Monitor::OnHeartbeat, &monitor);
  std::unique_ptr<Recorder> recorder;
  if (!log_path.empty()) {
    recorder = std::make_unique<Recorder>(log_path);
    if (!recorder->good()) {
      std::fprintf(stderr, "hmpc up: error: cannot write the log '%s'\n", log_path.c_str());
      return 1;
    }
    lcm->subscribe(".*", &Recorder::OnMessage, recorder.get());
  }
  InstallStopSignals();
  std::atomic<bool> running{true};
  std::thread receiver([&] {
    while (running.load()) lcm->handleTimeout(20);
  });

  std::vector<std::string> common;
  if (!url.empty()) common = {"--url", url};
  std::vector<Child> children;
  if (estimate && estimator_process) {
    Child estimator{"estimate", {"estimate"}, -1, 0, false};
    estimator.args.insert(estimator.args.end(), estimate_args.begin(), estimate_args.end());
    children.push_back(estimator);
  }
  Child control{"control", {"control"}, -1, 0, false};
  control.args.insert(control.args.end(), control_args.begin(), control_args.end());
  Child plan{"plan", {"plan", "--scenario", scenario_name}, -1, 0, false};
  plan.args.insert(plan.args.end(), plan_extra.begin(), plan_extra.end());
  Child sim{"sim", {"sim", "--scenario", scenario_name, "--seconds", std::to_string(seconds), "--seed", seed}, -1, 0,
            false};
  sim.args.insert(sim.args.end(), sim_extra.begin(), sim_extra.end());
  children.insert(children.end(), {control, plan, sim});
  const std::string self = SelfPath();
  const auto started = std::chrono::steady_clock::now();
  for (Child& c : children) {
    c.args.insert(c.args.end(), common.begin(), common.end());
    // In lockstep the robot waits for the planner anyway: then the planner keeps its full priority.
    c.pid = Spawn(self, c.args, c.name == "plan" && !lockstep ? 10 : 0);
    std::printf("hmpc up: started %s (pid %d)\n", c.name.c_str(), c.pid);
    // The planner warms up on the first state; the controller falls back until its first policy.
    if (c.name == "plan") std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  PrintHowToWatch(ResolveLcmUrl(url));
  std::fflush(stdout);

  auto next_line = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  bool stopping = false;
  for (;;) {
    bool all_exited = true, sim_done = false;
    for (Child& c : children) {
      if (!c.exited) {
        int status = 0;
        rusage usage{};
        if (wait4(c.pid, &status, WNOHANG, &usage) == c.pid) {
          c.exited = true;
          c.status = status;
          c.cpu_seconds = usage.ru_utime.tv_sec + 1e-6 * usage.ru_utime.tv_usec + usage.ru_stime.tv_sec +
                          1e-6 * usage.ru_stime.tv_usec;
          std::printf("hmpc up: %s exited (%s %d)\n", c.name.c_str(), WIFEXITED(status) ? "status" : "signal",
                      WIFEXITED(status) ? WEXITSTATUS(status) : WTERMSIG(status));
          std::fflush(stdout);
        }
      }
      all_exited = all_exited && c.exited;
      if (c.name == "sim") sim_done = c.exited;
    }
    if (all_exited) break;
    // The run ends with the sim (its --seconds) or when any child fails or on Ctrl-C: then stop the rest.
    bool failed = false;
    for (const Child& c : children) failed = failed || (c.exited && c.name != "sim");
    if (!stopping && (sim_done || failed || StopToken().stop_requested())) {
      stopping = true;
      for (Child& c : children) {
        if (!c.exited) kill(c.pid, SIGTERM);
      }
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_line && !stopping) {
      next_line += std::chrono::seconds(1);
      std::printf("hmpc up: %s\n", monitor.Line().c_str());
      std::fflush(stdout);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  running.store(false);
  receiver.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::string cpu;
  double total_cpu = 0;
  for (const Child& c : children) {
    char part[80];
    std::snprintf(part, sizeof(part), "%s%s %.1f s", cpu.empty() ? "" : ", ", c.name.c_str(), c.cpu_seconds);
    cpu += part;
    total_cpu += c.cpu_seconds;
  }
  std::printf("hmpc up: CPU time %s of %.1f s wall: %.0f%% of the machine's %ld cores\n", cpu.c_str(), wall,
              100 * total_cpu / (wall * std::max(1L, sysconf(_SC_NPROCESSORS_ONLN))), sysconf(_SC_NPROCESSORS_ONLN));
  if (recorder) std::printf("hmpc up: recorded %ld messages to %s\n", recorder->count(), log_path.c_str());
  int result = 0;
  for (const Child& c : children) {
    const bool ok = WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0;
    if (ok) continue;
    if (c.name == "sim" && WIFEXITED(c.status) && WEXITSTATUS(c.status) == 3) {
      result = result == 0 ? 3 : result;
    } else {
      result = 1;
    }
  }
  std::printf("hmpc up: %s\n", result == 0 ? "all processes finished cleanly; the robot did not fall"
                                           : result == 3 ? "the robot fell" : "a process failed");
  return result;
}

}  // namespace hmpc
