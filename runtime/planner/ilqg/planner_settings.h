// Planner settings as one layer of the precedence robot defaults < behavior < scenario < flags: every field is
// optional, and a field left unset keeps the value of the layers below. IlqgOptions' defaults are the robot's;
// a behavior's costs bound their own substep (CostDefinition::max_substep, the shorter of it and the planner's
// applying); a scenario file's `planning:` block and the command line's flags are PlannerSettings.
#pragma once

#include <optional>

#include "runtime/model/smooth_contact.h"
#include "runtime/planner/ilqg/ilqg_planner.h"

namespace hmpc {

struct PlannerSettings {
  std::optional<int> threads;
  std::optional<int> knots;
  std::optional<double> horizon;           ///< seconds
  std::optional<int> fd_stride;
  std::optional<double> max_substep;       ///< seconds; 0 integrates each knot interval in one step
  std::optional<int> sweeps;
  std::optional<int> line_search_batch;    ///< 0 rolls every line-search step out at once
  std::optional<bool> predict_transitions;
  std::optional<bool> plan_ahead;
  /// Lockstep runs only: the robot time one planning iteration takes (seconds). It models a planner that
  /// fast, not the machine's own; ClosedLoopOptions::lockstep_plan_time is the loop's default.
  std::optional<double> lockstep_iteration;
  /// The planning model's contacts (a scenario's `planning: {contacts}`, `--planning-contacts`); not an
  /// IlqgOptions field: the commands resolve it against the robot's description (ResolvePlanningContacts).
  std::optional<PlanningContacts> planning_contacts;

  /// Sets the fields that are set in `options`, leaving the others as they are.
  void ApplyTo(IlqgOptions* options) const {
    if (threads) options->threads = *threads;
    if (knots) options->schedule.knots = *knots;
    if (horizon) options->schedule.horizon = *horizon;
    if (fd_stride) options->fd_stride = *fd_stride;
    if (max_substep) options->max_substep = *max_substep;
    if (sweeps) options->sweeps = *sweeps;
    if (line_search_batch) options->line_search_batch = *line_search_batch;
    if (predict_transitions) options->predict_transitions = *predict_transitions;
    if (plan_ahead) options->plan_ahead = *plan_ahead;
  }

  /// This layer over `below`: each field this one sets wins.
  PlannerSettings Over(const PlannerSettings& below) const {
    PlannerSettings out = below;
    if (threads) out.threads = threads;
    if (knots) out.knots = knots;
    if (horizon) out.horizon = horizon;
    if (fd_stride) out.fd_stride = fd_stride;
    if (max_substep) out.max_substep = max_substep;
    if (sweeps) out.sweeps = sweeps;
    if (line_search_batch) out.line_search_batch = line_search_batch;
    if (predict_transitions) out.predict_transitions = predict_transitions;
    if (plan_ahead) out.plan_ahead = plan_ahead;
    if (lockstep_iteration) out.lockstep_iteration = lockstep_iteration;
    if (planning_contacts) out.planning_contacts = planning_contacts;
    return out;
  }
};

}  // namespace hmpc
