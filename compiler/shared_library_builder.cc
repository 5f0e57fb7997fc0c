#include "compiler/shared_library_builder.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

extern char** environ;

namespace hmpc {
namespace compiler {

CxxToolchain DefaultToolchain() {
  CxxToolchain t;
  if (const char* cxx = std::getenv("CXX"); cxx && *cxx) t.compiler = cxx;
  if (const char* include = std::getenv("HMPC_INCLUDE_DIR"); include && *include) {
    t.include_dirs.push_back(include);
  } else {
    t.include_dirs.push_back(HMPC_SOURCE_DIR);
  }
  t.include_dirs.push_back(HMPC_MUJOCO_INCLUDE_DIR);
  std::istringstream flags(HMPC_BEHAVIOR_CODEGEN_FLAGS);
  for (std::string flag; flags >> flag;) t.codegen_flags.push_back(flag);
  if (t.codegen_flags.empty()) t.codegen_flags.push_back("-O2");
  return t;
}

namespace {

// Runs argv (no shell), feeding `input` on stdin; returns the exit status (-1 when it could not start) and the
// merged stdout and stderr in `output`.
int Run(const std::vector<std::string>& argv, const std::string& input, std::string* output) {
  int in_pipe[2], out_pipe[2];
  if (pipe(in_pipe) != 0) return -1;
  if (pipe(out_pipe) != 0) {
    close(in_pipe[0]);
    close(in_pipe[1]);
    return -1;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in_pipe[0], 0);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 2);
  posix_spawn_file_actions_addclose(&actions, in_pipe[1]);
  posix_spawn_file_actions_addclose(&actions, out_pipe[0]);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(in_pipe[0]);
  close(out_pipe[1]);
  if (spawned != 0) {
    close(in_pipe[1]);
    close(out_pipe[0]);
    *output = "cannot run '" + argv[0] + "': " + std::strerror(spawned) + " (install build-essential or set CXX)";
    return -1;
  }
  // The source is small (tens of kB) but could exceed the pipe buffer: write it all, then read the output.
  size_t written = 0;
  while (written < input.size()) {
    const ssize_t n = write(in_pipe[1], input.data() + written, input.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    written += static_cast<size_t>(n);
  }
  close(in_pipe[1]);
  char buffer[4096];
  for (;;) {
    const ssize_t n = read(out_pipe[0], buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    output->append(buffer, static_cast<size_t>(n));
  }
  close(out_pipe[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::string> CommonFlags(const CxxToolchain& t) {
  std::vector<std::string> argv = {t.compiler, "-std=c++17", "-x", "c++", "-Wall", "-Wextra", "-Werror"};
  for (const std::string& dir : t.include_dirs) argv.push_back("-I" + dir);
  return argv;
}

}  // namespace

bool BuildSharedLibrary(const CxxToolchain& toolchain, const std::string& source, const std::string& output,
                        std::string* error) {
  std::vector<std::string> argv = CommonFlags(toolchain);
  // Without -ffast-math and for the processor hmpc was built for: a compiled spec must compute the residuals
  // of the same spec built into hmpc bit for bit, or a run with it is a different run.
  argv.insert(argv.end(), toolchain.codegen_flags.begin(), toolchain.codegen_flags.end());
  for (const char* flag : {"-fPIC", "-shared", "-DHMPC_BEHAVIOR_SHARED_LIBRARY", "-o"}) argv.push_back(flag);
  argv.push_back(output);
  argv.push_back("-");
  argv.push_back("-lmujoco");
  std::string log;
  const int status = Run(argv, source, &log);
  if (status != 0) {
    *error = "the C++ compiler failed (exit " + std::to_string(status) + "):\n" + log;
    return false;
  }
  return true;
}

bool CheckCompiles(const CxxToolchain& toolchain, const std::string& source, std::string* error) {
  std::vector<std::string> argv = CommonFlags(toolchain);
  argv.push_back("-fsyntax-only");
  argv.push_back("-DHMPC_BEHAVIOR_SHARED_LIBRARY");
  argv.push_back("-");
  std::string log;
  const int status = Run(argv, source, &log);
  if (status != 0) {
    *error = "the generated code does not compile (exit " + std::to_string(status) + "):\n" + log;
    return false;
  }
  return true;
}

bool WriteFileIfChanged(const std::string& path, const std::string& text, std::string* error) {
  {
    std::ifstream in(path, std::ios::binary);
    if (in) {
      std::ostringstream current;
      current << in.rdbuf();
      if (current.str() == text) return true;
    }
  }
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) {
      *error = "cannot write '" + temporary + "'";
      return false;
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    *error = "cannot rename '" + temporary + "' to '" + path + "': " + std::strerror(errno);
    return false;
  }
  return true;
}

}  // namespace compiler
}  // namespace hmpc
