#include "runtime/cli/planner_flags.h"

namespace hmpc {

bool ParsePlannerFlag(const std::string& flag, ArgumentCursor& cursor, IlqgOptions* options) {
  if (flag == "--threads") {
    options->threads = cursor.Integer(flag, 1, 256);
  } else if (flag == "--knots") {
    options->schedule.knots = cursor.Integer(flag, 3, 200);
  } else if (flag == "--horizon") {
    options->schedule.horizon = cursor.Number(flag, 0.05, 5);
  } else if (flag == "--fd-stride") {
    options->fd_stride = cursor.Integer(flag, 1, 100);
  } else if (flag == "--substep") {
    options->max_substep = cursor.Number(flag, 0, 1);
  } else if (flag == "--sweeps") {
    options->sweeps = cursor.Integer(flag, 1, 20);
  } else if (flag == "--ls-batch") {
    options->line_search_batch = cursor.Integer(flag, 0, 100);
  } else if (flag == "--no-predict") {
    options->predict_transitions = false;
  } else {
    return false;
  }
  return true;
}

const std::vector<std::string>& PlannerFlags() {
  static const std::vector<std::string> flags = {"--threads", "--knots",  "--horizon",  "--fd-stride",
                                                 "--substep", "--sweeps", "--ls-batch", "--no-predict"};
  return flags;
}

}  // namespace hmpc
