// Command-line errors: one line, exit status 2.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace hmpc {

/// Thrown for bad arguments; main prints "hmpc: error: <what>" and exits with status 2.
class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& what) : std::runtime_error(what) {}
};

/// Walks the arguments of one subcommand.
class ArgumentCursor {
 public:
  ArgumentCursor(std::vector<std::string> args, std::string command)
      : args_(std::move(args)), command_(std::move(command)) {}
  bool done() const { return index_ >= args_.size(); }
  const std::string& Next() { return args_[index_++]; }
  /// The value after flag `flag` (consumed), or a UsageError naming the flag.
  std::string Value(const std::string& flag);
  double Number(const std::string& flag, double min, double max);
  int Integer(const std::string& flag, int min, int max);
  [[noreturn]] void Unknown(const std::string& arg, const std::vector<std::string>& valid) const;
  const std::string& command() const { return command_; }

 private:
  std::vector<std::string> args_;
  std::string command_;
  size_t index_ = 0;
};

}  // namespace hmpc
