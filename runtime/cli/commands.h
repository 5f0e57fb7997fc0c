// The subcommands of the hmpc program.
#pragma once

#include <string>
#include <vector>

namespace hmpc {

/// `hmpc run SCENARIO ...`: a closed loop in simulation. Returns the exit status.
int RunCommand(const std::vector<std::string>& args);
/// `hmpc bench plan ...`: planner timing on the standing humanoid. Returns the exit status.
int BenchCommand(const std::vector<std::string>& args);

}  // namespace hmpc
