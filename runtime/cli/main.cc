// hmpc: one program with subcommands, like git.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "runtime/cli/commands.h"
#include "runtime/cli/usage_error.h"
#include "runtime/cli/scenario_catalog.h"

namespace {

const char* kUsage =
    "usage: hmpc <command> [arguments]\n"
    "\n"
    "commands:\n"
    "  run SCENARIO|FILE.yaml [--lockstep|--realtime] [--seconds S] [--seed N] [--push F@T[:D][:DX,DY]]... [--no-push]\n"
    "            [--json] [--trace FILE.csv] [--threads N] [--plan-ms MS|measured] [--progress S] [--model FILE]\n"
    "            [--behaviors LIB] [--cost NAME] [--weight [COST.]TERM=W]... [--param NAME=V[,V...]]...\n"
    "            [--knots K] [--horizon H] [--fd-stride N] [--substep S] [--sweeps N] [--ls-batch N] [--no-predict]\n"
    "            [--no-plan-ahead] [--planning-contacts mujoco|smooth] [--robot-description FILE.yaml]\n"
    "            [--estimate|--true-state|--shadow-estimate]\n"
    "            [--video FILE.mp4 [--video-size WxH] [--video-camera track|NAME]]\n"
    "            [--view [--view-size WxH] [--view-fps N] [--view-scale S] [--view-priority idle|low|normal]]\n"
    "      closed-loop MPC of the humanoid in simulation, SCENARIO one of those listed at the end or a scenario\n"
    "      file (spec/scenario.md); progress once a second, every cost switch as it happens\n"
    "  run --list\n"
    "      the built-in scenarios with their files\n"
    "  check FILE... [--format text|json] [--no-compile]\n"
    "      validate behavior specs against their robot model and test-compile the generated code\n"
    "  explain FILE [COST] [--format text|json]\n"
    "      the flattened cost: terms with their origin class, residual, norm, weight; transitions\n"
    "  model [ROBOT|FILE.yaml] [--json]\n"
    "      a robot's planning description (spec/robot.md), checked: its planning contacts and contact spheres\n"
    "  compile FILE -o LIB.so [--emit-cpp FILE.cc]\n"
    "      compile a behavior into a shared library for run --behaviors\n"
    "  up [--in-process] [--scenario NAME] [--seconds S] [--seed N] [--lockstep] [--log FILE] [--url URL] [--pushes]\n"
    "     [--mass-scale X] [--friction-scale X] [--contact-timeconst T] [--behaviors LIB.so] [--cost NAME]\n"
    "     [--knots K] [--threads N] [--estimate [--estimator control|process]|--true-state]\n"
    "      the system as separate processes over LCM (sim, plan, control; with --estimate the estimator, inside\n"
    "      control or as a process of its own); run it in\n"
    "      scripts/netns-run.sh;\n"
    "      it prints how to watch it (spy, view, op) from another terminal\n"
    "  op [--url URL] status | switch COST | weight [COST.]TERM W | set PARAM V... | pause | resume\n"
    "      the operator console: each command acknowledged or refused with the reason\n"
    "  view [--url URL] [--size WxH] [--fps N] [--scale S] [--seconds S] [--wait S] [--model FILE] [--behaviors LIB]\n"
    "       [--screenshot FILE.ppm@S]... [--priority idle|low|normal] [--print-layout]\n"
    "      the operator's window on a running system: the robot, the plan, the planner's timing; switch costs,\n"
    "      move weights and parameters, pause and resume (needs a display, or xvfb-run)\n"
    "  spy [echo CHANNEL] [--log FILE] [--types PATH]... [--json] [--count N] [--timeout S] [--window S] [--url URL]\n"
    "      the monitor: a table per channel (type, count, rate, jitter, bandwidth over the last --window seconds,\n"
    "      undecodable, last seen)\n"
    "  replay FILE [--scenario NAME] [--threshold U] [--json] [--video FILE.mp4 [--video-size WxH]\n"
    "         [--video-camera track|NAME] [--video-only]]\n"
    "      re-run the planner on a log of hmpc up --log (its scenario unless --scenario names one); report where\n"
    "      its policies differ from the logged ones; --video renders the logged robot states\n"
    "  sim | plan | control | estimate [--url URL] ...\n"
    "      one process of the system: the robot (1 kHz physics; --sensors: its sensor readings and, apart, its\n"
    "      true state), the MPC planner, the 1 kHz controller (--estimate: on its own estimate of the sensors'\n"
    "      readings), the state estimator\n"
    "  bench plan [--threads N] [--knots K] [--horizon H] [--fd-stride N] [--substep S] [--sweeps N]\n"
    "             [--ls-batch N] [--no-predict] [--no-plan-ahead] [--planning-contacts mujoco|smooth]\n"
    "             [--passes N] [--json] [--model FILE] [--scenario NAME [--seconds S]]\n"
    "      planner timing on the standing humanoid; with --scenario, every iteration of a lockstep run of that\n"
    "      scenario with its own settings\n"
    "  bench fidelity [SCENARIO] [--seconds S] [--seed N] [--step H] [--json] [planner flags]\n"
    "      how far each planning contact model's open-loop prediction drifts from the simulated robot\n"
    "  bench estimate LOG [--json] [--trace FILE.csv] [--model FILE] [--calibration-seconds S]\n"
    "      this build's state estimator on the sensor readings of an hmpc up --estimate --log, against the true\n"
    "      states logged beside them (and the log's own estimates against the same truth)\n"
    "  help\n"
    "      this text\n"
    "\n"
    "Models are found as given or under HMPC_MODEL_PATH (colon-separated), then " HMPC_DEFAULT_MODEL_PATH ".\n";

// MuJoCo warns on stderr whenever a simulation goes unstable. Planner rollouts of rejected line-search steps do
// that routinely and harmlessly (the planner detects and discards them), and the simulated robot reports its
// own divergence (SimulatedRobot::Diverged), so the warnings are not printed.
void IgnoreWarning(const char*) {}

}  // namespace

int main(int argc, char** argv) {
  mju_user_warning = IgnoreWarning;
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "help" || args[0] == "--help" || args[0] == "-h") {
    FILE* out = args.empty() ? stderr : stdout;
    std::fputs(kUsage, out);
    std::fputs("\nscenarios of hmpc run:\n", out);
    std::fputs(hmpc::FormatScenarioList("  ", false).c_str(), out);
    return args.empty() ? 2 : 0;
  }
  const std::string command = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  try {
    if (command == "run") return hmpc::RunCommand(rest);
    if (command == "bench") return hmpc::BenchCommand(rest);
    if (command == "check") return hmpc::CheckCommand(rest);
    if (command == "explain") return hmpc::ExplainCommand(rest);
    if (command == "compile") return hmpc::CompileCommand(rest);
    if (command == "model") return hmpc::ModelCommand(rest);
    if (command == "sim") return hmpc::SimCommand(rest);
    if (command == "plan") return hmpc::PlanCommand(rest);
    if (command == "control") return hmpc::ControlCommand(rest);
    if (command == "estimate") return hmpc::EstimateCommand(rest);
    if (command == "up") return hmpc::UpCommand(rest);
    if (command == "op") return hmpc::OpCommand(rest);
    if (command == "view") return hmpc::ViewCommand(rest);
    if (command == "spy") return hmpc::SpyCommand(rest);
    if (command == "replay") return hmpc::ReplayCommand(rest);
    throw hmpc::UsageError("unknown command '" + command +
                           "' (valid: run, bench, check, explain, compile, model, sim, plan, control, up, op, view, spy, replay, help)");
  } catch (const hmpc::UsageError& e) {
    std::fprintf(stderr, "hmpc: error: %s\n", e.what());
    return 2;
  }
}
