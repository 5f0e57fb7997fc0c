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
    settings_.threads = Integer(flag, cursor, R::threads);
  } else if (flag == "--knots") {
    settings_.knots = Integer(flag, cursor, R::knots);
  } else if (flag == "--horizon") {
    settings_.horizon = Number(flag, cursor, R::horizon);
  } else if (flag == "--fd-stride") {
    settings_.fd_stride = Integer(flag, cursor, R::fd_stride);
  } else if (flag == "--substep") {
    settings_.max_substep = Number(flag, cursor, R::max_substep);
  } else if (flag == "--sweeps") {
    settings_.sweeps = Integer(flag, cursor, R::sweeps);
  } else if (flag == "--ls-batch") {
    settings_.line_search_batch = Integer(flag, cursor, R::line_search_batch);
  } else if (flag == "--no-predict") {
    settings_.predict_transitions = false;
  } else if (flag == "--no-plan-ahead") {
    settings_.plan_ahead = false;
  } else if (flag == "--planning-contacts") {
    const std::string name = cursor.Value(flag);
    PlanningContacts contacts;
    if (!PlanningContactsFromName(name, &contacts)) {
      throw UsageError("--planning-contacts: unknown '" + name + "' (valid: mujoco, smooth)");
    }
    settings_.planning_contacts = contacts;
  } else if (flag == "--robot-description") {
    robot_description_ = cursor.Value(flag);
  } else {
    return false;
  }
  return true;
}

std::vector<std::string> PlannerFlagValues::ToArguments() const {
  std::vector<std::string> out;
  auto number = [&out](const char* flag, double v) {
    char text[32];
    std::snprintf(text, sizeof(text), "%.17g", v);
    out.insert(out.end(), {flag, text});
  };
  const PlannerSettings& p = settings_;
  if (p.threads) out.insert(out.end(), {"--threads", std::to_string(*p.threads)});
  if (p.knots) out.insert(out.end(), {"--knots", std::to_string(*p.knots)});
  if (p.horizon) number("--horizon", *p.horizon);
  if (p.fd_stride) out.insert(out.end(), {"--fd-stride", std::to_string(*p.fd_stride)});
  if (p.max_substep) number("--substep", *p.max_substep);
  if (p.sweeps) out.insert(out.end(), {"--sweeps", std::to_string(*p.sweeps)});
  if (p.line_search_batch) out.insert(out.end(), {"--ls-batch", std::to_string(*p.line_search_batch)});
  if (p.predict_transitions == false) out.push_back("--no-predict");
  if (p.plan_ahead == false) out.push_back("--no-plan-ahead");
  if (p.planning_contacts) out.insert(out.end(), {"--planning-contacts", PlanningContactsName(*p.planning_contacts)});
  if (!robot_description_.empty()) out.insert(out.end(), {"--robot-description", robot_description_});
  return out;
}

const std::vector<std::string>& PlannerFlags() {
  static const std::vector<std::string> flags = {"--threads", "--knots",  "--horizon",  "--fd-stride",
                                                 "--substep", "--sweeps", "--ls-batch", "--no-predict",
                                                 "--no-plan-ahead", "--planning-contacts",
                                                 "--robot-description"};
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
