// The subcommands of the hmpc program.
#pragma once

#include <string>
#include <vector>

namespace hmpc {

/// `hmpc run SCENARIO ...`: a closed loop in simulation. Returns the exit status.
int RunCommand(const std::vector<std::string>& args);
/// `hmpc bench plan ...`: planner timing on the standing humanoid. Returns the exit status.
int BenchCommand(const std::vector<std::string>& args);
/// `hmpc bench fidelity [SCENARIO] ...`: the planning contact models' open-loop predictions against the robot.
int BenchFidelityCommand(const std::vector<std::string>& args);
/// `hmpc bench estimate LOG ...`: this build's estimator on a log's sensor readings, against its true states.
int BenchEstimateCommand(const std::vector<std::string>& args);
class PlannerFlagValues;
/// `hmpc bench plan --scenario NAME [--seconds S]`: every iteration of a lockstep run of the scenario, timed.
int BenchScenarioCommand(const std::string& name, const PlannerFlagValues& flags, double seconds, bool json);
/// `hmpc check FILE...`: validate behavior specs and test-compile their generated code.
int CheckCommand(const std::vector<std::string>& args);
/// `hmpc explain FILE [COST]`: the flattened cost.
int ExplainCommand(const std::vector<std::string>& args);
/// `hmpc model [ROBOT|FILE.yaml]`: a robot's planning description, checked, its contact spheres resolved.
int ModelCommand(const std::vector<std::string>& args);
/// `hmpc compile FILE -o LIB`: a behavior compiled into a loadable shared library.
int CompileCommand(const std::vector<std::string>& args);
/// The processes of the LCM system: `hmpc sim`, `hmpc plan`, `hmpc control`, and `hmpc up` (all of them).
int SimCommand(const std::vector<std::string>& args);
int PlanCommand(const std::vector<std::string>& args);
int ControlCommand(const std::vector<std::string>& args);
/// `hmpc estimate`: the state from the robot's sensors.
int EstimateCommand(const std::vector<std::string>& args);
int UpCommand(const std::vector<std::string>& args);
}  // namespace hmpc

namespace lcm {
class LCM;
}  // namespace lcm

namespace hmpc {
class StopToken;
/// The same three processes, also on an LCM instance shared within one process (hmpc up --in-process, memq://),
/// whose owner runs the one thread that handles messages (null: their own). They stop when `stop` says so (sim
/// also at its end).
int RunSim(const std::vector<std::string>& args, lcm::LCM* shared, const StopToken& stop);
int RunPlan(const std::vector<std::string>& args, lcm::LCM* shared, const StopToken& stop);
int RunControl(const std::vector<std::string>& args, lcm::LCM* shared, const StopToken& stop);
int RunEstimate(const std::vector<std::string>& args, lcm::LCM* shared, const StopToken& stop);
/// `hmpc op ...`: the operator console.
int OpCommand(const std::vector<std::string>& args);
/// `hmpc view ...`: the operator's window on a running system.
int ViewCommand(const std::vector<std::string>& args);
/// `hmpc spy ...`: the monitor.
int SpyCommand(const std::vector<std::string>& args);
/// `hmpc replay FILE`: the planner re-run on a logged run's states, compared with the logged policies.
int ReplayCommand(const std::vector<std::string>& args);

}  // namespace hmpc
