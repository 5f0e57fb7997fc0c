#include "runtime/cli/planner_flags.h"

#include <cstdio>
#include <map>

#include "runtime/planner/ilqg/option_ranges.h"

namespace hmpc {
namespace {

using R = IlqgOptionRanges;

int Integer(const std::string& flag, ArgumentCursor& cursor, IntRange range) {
  return cursor.Integer(flag, range.min, range.max);
}

double Number(const std::string& flag, ArgumentCursor& cursor, RealRange range) {
  return cursor.Number(flag, range.min, range.max);
}

}  // namespace

bool PlannerFlagValues::Parse(const std::string& flag, ArgumentCursor& cursor) {
  if (flag == "--threads") {
    threads_ = Integer(flag, cursor, R::threads);
  } else if (flag == "--knots") {
    knots_ = Integer(flag, cursor, R::knots);
  } else if (flag == "--horizon") {
    horizon_ = Number(flag, cursor, R::horizon);
  } else if (flag == "--fd-stride") {
    fd_stride_ = Integer(flag, cursor, R::fd_stride);
  } else if (flag == "--substep") {
    max_substep_ = Number(flag, cursor, R::max_substep);
  } else if (flag == "--sweeps") {
    sweeps_ = Integer(flag, cursor, R::sweeps);
  } else if (flag == "--ls-batch") {
    line_search_batch_ = Integer(flag, cursor, R::line_search_batch);
  } else if (flag == "--no-predict") {
    no_predict_ = true;
  } else if (flag == "--no-plan-ahead") {
    no_plan_ahead_ = true;
  } else {
    return false;
  }
  return true;
}

void PlannerFlagValues::ApplyTo(IlqgOptions* options) const {
  if (threads_) options->threads = *threads_;
  if (knots_) options->schedule.knots = *knots_;
  if (horizon_) options->schedule.horizon = *horizon_;
  if (fd_stride_) options->fd_stride = *fd_stride_;
  if (max_substep_) options->max_substep = *max_substep_;
  if (sweeps_) options->sweeps = *sweeps_;
  if (line_search_batch_) options->line_search_batch = *line_search_batch_;
  if (no_predict_) options->predict_transitions = false;
  if (no_plan_ahead_) options->plan_ahead = false;
}

std::vector<std::string> PlannerFlagValues::ToArguments() const {
  std::vector<std::string> out;
  auto number = [&out](const char* flag, double v) {
    char text[32];
    std::snprintf(text, sizeof(text), "%.17g", v);
    out.insert(out.end(), {flag, text});
  };
  if (threads_) out.insert(out.end(), {"--threads", std::to_string(*threads_)});
  if (knots_) out.insert(out.end(), {"--knots", std::to_string(*knots_)});
  if (horizon_) number("--horizon", *horizon_);
  if (fd_stride_) out.insert(out.end(), {"--fd-stride", std::to_string(*fd_stride_)});
  if (max_substep_) number("--substep", *max_substep_);
  if (sweeps_) out.insert(out.end(), {"--sweeps", std::to_string(*sweeps_)});
  if (line_search_batch_) out.insert(out.end(), {"--ls-batch", std::to_string(*line_search_batch_)});
  if (no_predict_) out.push_back("--no-predict");
  if (no_plan_ahead_) out.push_back("--no-plan-ahead");
  return out;
}

const std::vector<std::string>& PlannerFlags() {
  static const std::vector<std::string> flags = {"--threads", "--knots",  "--horizon",  "--fd-stride",
                                                 "--substep", "--sweeps", "--ls-batch", "--no-predict",
                                                 "--no-plan-ahead"};
  return flags;
}

std::string DescribeTuning(const IlqgOptions& options) {
  char substep[32] = "none";  // 0: one Euler step per knot interval
  if (options.max_substep > 0) std::snprintf(substep, sizeof(substep), "%g s", options.max_substep);
  char line[160];
  std::snprintf(line, sizeof(line),
                "substep %s, fd stride %d, sweeps %d, line-search batch %d, prediction %s, plan ahead %s", substep,
                options.fd_stride, options.sweeps, options.line_search_batch,
                options.predict_transitions ? "on" : "off", options.plan_ahead ? "on" : "off");
  return line;
}

std::string DescribeCostSubsteps(const IlqgPlanner& planner, const BehaviorLibrary& library) {
  std::map<double, std::string> by_substep;
  for (size_t c = 0; c < library.costs.size(); c++) {
    const double substep = planner.MaxSubstep(static_cast<int>(c));
    if (substep == planner.options().max_substep) continue;
    std::string& names = by_substep[substep];
    names += (names.empty() ? "" : ", ") + library.costs[c].name;
  }
  std::string out;
  for (const auto& [substep, names] : by_substep) {
    char value[32];
    std::snprintf(value, sizeof(value), "%g s", substep);
    out += (out.empty() ? "" : "; ") + std::string(value) + " in " + names;
  }
  return out;
}

}  // namespace hmpc
