// The Catch2 entry point of the test suite.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <mujoco/mujoco.h>

#include <cstdio>

namespace {

// Without a handler MuJoCo appends every warning to MUJOCO_LOG.TXT in the working directory; some tests drive
// rollouts to divergence on purpose. Their warnings go to the test log instead.
void PrintWarning(const char* message) { std::fprintf(stderr, "MuJoCo warning: %s\n", message); }

}  // namespace

int main(int argc, char** argv) {
  mju_user_warning = PrintWarning;
  return Catch::Session().run(argc, argv);
}
