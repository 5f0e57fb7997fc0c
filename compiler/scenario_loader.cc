#include "compiler/scenario_loader.h"

#include <cmath>

#include "compiler/yaml_source.h"
#include "runtime/planner/ilqg/option_ranges.h"

namespace hmpc {
namespace compiler {
namespace {

std::string RangeText(double min, double max) { return "[" + FormatNumber(min) + ", " + FormatNumber(max) + "]"; }

class ScenarioReader {
 public:
  ScenarioReader(const YamlSource& source, const std::vector<const BehaviorLibrary*>& libraries, Diagnostics* d)
      : source_(source), libraries_(libraries), d_(d) {}

  void Read(Scenario* s) {
    s->name = FileStem(source_.file);
    s->source = source_.file;
    MappingReader top(source_, source_.root, "scenario", d_);
    if (!top.ok()) return;
    ReadString(source_, top.Required("description"), "description", d_, &s->description);
    ReadBehavior(top.Required("behavior"), s);
    ReadStart(top.Required("start"), s);
    Number(top.Required("seconds"), "seconds", 0.001, 1e6, &s->seconds);
    if (const YAML::Node n = top.Optional("pushes"); n.IsDefined()) ReadPushes(n, s);
    if (const YAML::Node n = top.Optional("commands"); n.IsDefined()) ReadCommands(n, s);
    if (const YAML::Node n = top.Optional("ground_patches"); n.IsDefined()) ReadGroundPatches(n, s);
    if (const YAML::Node n = top.Optional("planning"); n.IsDefined()) ReadPlanning(n, &s->planning);
    if (const YAML::Node n = top.Optional("measure"); n.IsDefined()) ReadMeasure(n, s);
    if (const YAML::Node n = top.Optional("pass"); n.IsDefined()) ReadPass(n, s);
    top.Finish();
  }

 private:
  bool Number(const YAML::Node& node, const std::string& what, double min, double max, double* value) {
    if (!node.IsDefined()) return false;
    double v = 0;
    if (!ReadNumber(source_, node, what, d_, &v)) return false;
    if (!(v >= min && v <= max)) {
      d_->Error(source_.Where(node), what + ": expected a number in " + RangeText(min, max) + ", found " + node.Scalar());
      return false;
    }
    *value = v;
    return true;
  }

  bool Integer(const YAML::Node& node, const std::string& what, IntRange range, int* value) {
    double v = 0;
    if (!ReadNumber(source_, node, what, d_, &v)) return false;
    if (v != std::floor(v) || !range.Contains(static_cast<int>(v)) || std::fabs(v) > 1e9) {
      d_->Error(source_.Where(node), what + ": expected an integer in [" + std::to_string(range.min) + ", " +
                                         std::to_string(range.max) + "], found " + node.Scalar());
      return false;
    }
    *value = static_cast<int>(v);
    return true;
  }

  // One of `choices`, by name; an error listing them otherwise.
  bool Choice(const YAML::Node& node, const std::string& what, const std::vector<std::string>& choices,
              std::string* value) {
    if (!ReadString(source_, node, what, d_, value)) return false;
    for (const std::string& c : choices) {
      if (*value == c) return true;
    }
    d_->Error(source_.Where(node), what + ": unknown '" + *value + "'" + SuggestName(*value, choices));
    return false;
  }

  void ReadBehavior(const YAML::Node& node, Scenario* s) {
    if (!node.IsDefined()) return;
    std::vector<std::string> names;
    for (const BehaviorLibrary* l : libraries_) names.push_back(l->name);
    if (!Choice(node, "behavior", names, &s->behavior)) return;
    for (const BehaviorLibrary* l : libraries_) {
      if (l->name == s->behavior) library_ = l;
    }
  }

  std::vector<std::string> CostNames() const {
    std::vector<std::string> names;
    if (library_) {
      for (const CostDefinition& c : library_->costs) names.push_back(c.name);
    }
    return names;
  }

  // A cost of the library (unchecked when the library is unknown: that error is reported once, at `behavior`).
  bool Cost(const YAML::Node& node, const std::string& what, std::string* name) {
    if (!ReadString(source_, node, what, d_, name)) return false;
    if (!library_ || library_->CostIndex(*name) >= 0) return true;
    d_->Error(source_.Where(node), what + ": behavior '" + library_->name + "' has no cost '" + *name + "'" +
                                       SuggestName(*name, CostNames()));
    return false;
  }

  void ReadStart(const YAML::Node& node, Scenario* s) {
    if (!node.IsDefined()) return;
    MappingReader start(source_, node, "start", d_);
    if (!start.ok()) return;
    std::string pose;
    if (Choice(start.Required("pose"), "start: pose", {"standing", "lying_on_back", "lying_on_front"}, &pose)) {
      s->start = pose == "standing"        ? Scenario::Start::kStanding
                 : pose == "lying_on_back" ? Scenario::Start::kLyingOnBack
                                           : Scenario::Start::kLyingOnFront;
    }
    if (const YAML::Node c = start.Optional("cost"); c.IsDefined()) Cost(c, "start: cost", &s->start_cost);
    start.Finish();
  }

  void ReadPushes(const YAML::Node& node, Scenario* s) {
    if (node.IsMap()) {
      MappingReader periodic(source_, node, "pushes", d_);
      PeriodicPushes p;
      Number(periodic.Required("every"), "pushes: every", 0.01, 1e6, &p.every);
      Number(periodic.Required("force"), "pushes: force", 0, 1e5, &p.force);
      Number(periodic.Required("duration"), "pushes: duration", 0.001, 10, &p.duration);
      periodic.Finish();
      s->periodic_pushes = p;
      return;
    }
    if (!node.IsSequence()) {
      d_->Error(source_.Where(node), "pushes: expected a mapping {every, force, duration} or a sequence of pushes "
                                     "{at, force, duration, direction}, found " + NodeKind(node));
      return;
    }
    for (size_t i = 0; i < node.size(); i++) {
      const std::string what = "pushes[" + std::to_string(i) + "]";
      MappingReader item(source_, node[i], what, d_);
      if (!item.ok()) continue;
      Push p;
      Number(item.Required("at"), what + ": at", 0, 1e6, &p.time);
      Number(item.Required("force"), what + ": force", 0, 1e5, &p.force);
      if (const YAML::Node n = item.Optional("duration"); n.IsDefined()) {
        Number(n, what + ": duration", 0.001, 10, &p.duration);
      }
      if (const YAML::Node n = item.Optional("direction"); n.IsDefined()) {
        std::vector<double> v;
        if (ReadNumbers(source_, n, what + ": direction", d_, &v)) {
          if (v.size() != 2 || (v[0] == 0 && v[1] == 0) || !std::isfinite(v[0]) || !std::isfinite(v[1])) {
            d_->Error(source_.Where(n), what + ": direction: expected two numbers [dx, dy], not both zero");
          } else {
            p.dx = v[0];
            p.dy = v[1];
          }
        }
      }
      item.Finish();
      s->pushes.push_back(p);
    }
  }

  // Two numbers, each in [min, max].
  bool Pair(const YAML::Node& node, const std::string& what, double min, double max, double* a, double* b) {
    std::vector<double> v;
    if (!ReadNumbers(source_, node, what, d_, &v)) return false;
    if (v.size() != 2 || !(v[0] >= min && v[0] <= max) || !(v[1] >= min && v[1] <= max)) {
      d_->Error(source_.Where(node), what + ": expected two numbers, each in " + RangeText(min, max));
      return false;
    }
    *a = v[0];
    *b = v[1];
    return true;
  }

  void ReadGroundPatches(const YAML::Node& node, Scenario* s) {
    if (!node.IsSequence()) {
      d_->Error(source_.Where(node), "ground_patches: expected a sequence of patches {center, half_size, friction}, "
                                     "found " + NodeKind(node));
      return;
    }
    for (size_t i = 0; i < node.size(); i++) {
      const std::string what = "ground_patches[" + std::to_string(i) + "]";
      MappingReader item(source_, node[i], what, d_);
      if (!item.ok()) continue;
      GroundPatch p;
      Pair(item.Required("center"), what + ": center", -1e4, 1e4, &p.center_x, &p.center_y);
      Pair(item.Required("half_size"), what + ": half_size", 0.001, 1e4, &p.half_x, &p.half_y);
      Number(item.Required("friction"), what + ": friction", 0.001, 10, &p.friction);
      item.Finish();
      s->ground_patches.push_back(p);
    }
  }

  void ReadCommands(const YAML::Node& node, Scenario* s) {
    if (!node.IsSequence()) {
      d_->Error(source_.Where(node), "commands: expected a sequence of commands, found " + NodeKind(node));
      return;
    }
    for (size_t i = 0; i < node.size(); i++) {
      const std::string what = "commands[" + std::to_string(i) + "]";
      MappingReader item(source_, node[i], what, d_);
      if (!item.ok()) continue;
      ScheduledCommand c;
      if (const YAML::Node at = item.Optional("at"); at.IsDefined()) Number(at, what + ": at", 0, 1e6, &c.time);
      const YAML::Node to = item.Optional("switch"), weight = item.Optional("weight"), set = item.Optional("set");
      const YAML::Node value = item.Optional("value");
      const int verbs = to.IsDefined() + weight.IsDefined() + set.IsDefined();
      if (verbs != 1) {
        d_->Error(source_.Where(node[i]), what + ": expected exactly one of switch: COST, weight: COST.TERM, "
                                              "set: PARAMETER; found " + std::to_string(verbs));
        item.Finish();
        continue;
      }
      if (to.IsDefined()) {
        c.command.kind = AgentCommand::Kind::kSwitchCost;
        Cost(to, what + ": switch", &c.command.cost);
        if (value.IsDefined()) d_->Error(source_.Where(value), what + ": a switch takes no value");
      } else if (weight.IsDefined()) {
        c.command.kind = AgentCommand::Kind::kSetWeight;
        ReadWeight(weight, value, what, &c.command);
      } else {
        c.command.kind = AgentCommand::Kind::kSetParameter;
        ReadParameter(set, value, what, &c.command);
      }
      item.Finish();
      s->commands.push_back(c);
    }
  }

  void ReadWeight(const YAML::Node& name_node, const YAML::Node& value, const std::string& what, AgentCommand* c) {
    std::string name;
    if (!ReadString(source_, name_node, what + ": weight", d_, &name)) return;
    const size_t dot = name.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == name.size()) {
      d_->Error(source_.Where(name_node), what + ": weight: expected COST.TERM, found '" + name + "'");
      return;
    }
    c->cost = name.substr(0, dot);
    c->term = name.substr(dot + 1);
    double w = 0;
    if (!value.IsDefined()) {
      d_->Error(source_.Where(name_node), what + ": a weight needs its value");
    } else if (ReadNumber(source_, value, what + ": value", d_, &w)) {
      c->values = {w};
    }
    if (!library_) return;
    const int cost = library_->CostIndex(c->cost);
    if (cost < 0) {
      d_->Error(source_.Where(name_node), what + ": weight: behavior '" + library_->name + "' has no cost '" +
                                              c->cost + "'" + SuggestName(c->cost, CostNames()));
      return;
    }
    std::vector<std::string> terms;
    for (const TermDefinition& t : library_->costs[cost].terms) {
      terms.push_back(t.name);
      if (t.name != c->term || c->values.empty()) continue;
      if (!(w >= t.weight_min && w <= t.weight_max)) {
        d_->Error(source_.Where(value), what + ": weight " + FormatNumber(w) + " of " + name + " outside its range " +
                                            RangeText(t.weight_min, t.weight_max));
      }
    }
    bool found = false;
    for (const std::string& t : terms) found = found || t == c->term;
    if (!found) {
      d_->Error(source_.Where(name_node), what + ": weight: cost '" + c->cost + "' has no term '" + c->term + "'" +
                                              SuggestName(c->term, terms));
    }
  }

  void ReadParameter(const YAML::Node& name_node, const YAML::Node& value, const std::string& what,
                     AgentCommand* c) {
    if (!ReadString(source_, name_node, what + ": set", d_, &c->parameter)) return;
    if (!value.IsDefined()) {
      d_->Error(source_.Where(name_node), what + ": setting a parameter needs its value");
    } else {
      ReadNumbers(source_, value, what + ": value", d_, &c->values);
    }
    if (!library_) return;
    const int index = library_->ParameterIndex(c->parameter);
    if (index < 0) {
      std::vector<std::string> names;
      for (const ParameterDefinition& p : library_->parameters) names.push_back(p.name);
      d_->Error(source_.Where(name_node), what + ": set: behavior '" + library_->name + "' has no parameter '" +
                                              c->parameter + "'" + SuggestName(c->parameter, names));
      return;
    }
    const ParameterDefinition& p = library_->parameters[index];
    if (!value.IsDefined() || c->values.empty()) return;
    if (c->values.size() != p.value.size()) {
      d_->Error(source_.Where(value), what + ": parameter '" + p.name + "' has " + std::to_string(p.value.size()) +
                                          " values, found " + std::to_string(c->values.size()));
      return;
    }
    for (double v : c->values) {
      if (!(v >= p.min && v <= p.max)) {
        d_->Error(source_.Where(value), what + ": value " + FormatNumber(v) + " of parameter '" + p.name +
                                            "' outside its range " + RangeText(p.min, p.max));
        return;
      }
    }
  }

  void ReadPlanning(const YAML::Node& node, PlannerSettings* p) {
    using R = IlqgOptionRanges;
    MappingReader planning(source_, node, "planning", d_);
    if (!planning.ok()) return;
    const auto integer = [&](const char* key, IntRange range, std::optional<int>* out) {
      const YAML::Node n = planning.Optional(key);
      int v = 0;
      if (n.IsDefined() && Integer(n, std::string("planning: ") + key, range, &v)) *out = v;
    };
    const auto real = [&](const char* key, RealRange range, std::optional<double>* out) {
      const YAML::Node n = planning.Optional(key);
      double v = 0;
      if (n.IsDefined() && Number(n, std::string("planning: ") + key, range.min, range.max, &v)) *out = v;
    };
    const auto flag = [&](const char* key, std::optional<bool>* out) {
      const YAML::Node n = planning.Optional(key);
      bool v = false;
      if (n.IsDefined() && ReadBool(source_, n, std::string("planning: ") + key, d_, &v)) *out = v;
    };
    integer("knots", R::knots, &p->knots);
    real("horizon", R::horizon, &p->horizon);
    integer("fd_stride", R::fd_stride, &p->fd_stride);
    real("max_substep", R::max_substep, &p->max_substep);
    integer("sweeps", R::sweeps, &p->sweeps);
    integer("line_search_batch", R::line_search_batch, &p->line_search_batch);
    flag("predict_transitions", &p->predict_transitions);
    flag("plan_ahead", &p->plan_ahead);
    real("lockstep_iteration", R::lockstep_iteration, &p->lockstep_iteration);
    if (const YAML::Node n = planning.Optional("contacts"); n.IsDefined()) {
      std::string name;
      PlanningContacts contacts;
      if (Choice(n, "planning: contacts", {PlanningContactsName(PlanningContacts::kMujoco),
                                           PlanningContactsName(PlanningContacts::kSmooth)}, &name) &&
          PlanningContactsFromName(name, &contacts)) {
        p->planning_contacts = contacts;
      }
    }
    planning.Finish();
  }

  void ReadMeasure(const YAML::Node& node, Scenario* s) {
    MappingReader measure(source_, node, "measure", d_);
    if (!measure.ok()) return;
    std::string kind;
    if (Choice(measure.Required("kind"), "measure: kind", MeasureKindNames(), &kind)) {
      MeasureKindFromName(kind, &s->measure);
    }
    const YAML::Node target = measure.Optional("target");
    const bool needs_target = s->measure == ScenarioMeasure::Kind::kWalk ||
                              s->measure == ScenarioMeasure::Kind::kTurn ||
                              s->measure == ScenarioMeasure::Kind::kReach ||
                              s->measure == ScenarioMeasure::Kind::kCreep;
    if (needs_target && !target.IsDefined()) {
      d_->Error(source_.Where(node), "measure: a " + kind + " measure needs a target: [x, y, z], or the name of a "
                                     "parameter the scenario's commands set");
    } else if (!needs_target && target.IsDefined()) {
      d_->Error(source_.Where(target), "measure: a " + kind + " measure takes no target");
    } else if (target.IsDefined()) {
      ReadTarget(target, s);
    }
    measure.Finish();
  }

  // [x, y, z], or a parameter: the value the scenario's commands give it at the start, else its default.
  void ReadTarget(const YAML::Node& node, Scenario* s) {
    if (node.IsSequence()) {
      if (ReadNumbers(source_, node, "measure: target", d_, &s->target) && s->target.size() != 3) {
        d_->Error(source_.Where(node), "measure: target: expected three numbers [x, y, z], found " +
                                           std::to_string(s->target.size()));
      }
      return;
    }
    std::string name;
    if (!ReadString(source_, node, "measure: target", d_, &name)) return;
    for (const ScheduledCommand& c : s->commands) {
      if (c.time == 0 && c.command.kind == AgentCommand::Kind::kSetParameter && c.command.parameter == name) {
        s->target = c.command.values;
      }
    }
    if (s->target.empty() && library_) {
      const int index = library_->ParameterIndex(name);
      if (index >= 0) s->target = library_->parameters[index].value;
    }
    if (s->target.empty()) {
      if (library_) {
        d_->Error(source_.Where(node), "measure: target: '" + name + "' is neither set at the start by the "
                                       "scenario's commands nor a parameter of behavior '" + library_->name + "'");
      }
      return;
    }
    if (s->target.size() != 3) {
      d_->Error(source_.Where(node), "measure: target: parameter '" + name + "' has " +
                                         std::to_string(s->target.size()) + " values, a target three");
    }
  }

  void ReadPass(const YAML::Node& node, Scenario* s) {
    if (!node.IsMap()) {
      d_->Error(source_.Where(node), "pass: expected a mapping of measure fields to bounds, found " + NodeKind(node));
      return;
    }
    const std::vector<std::string> names = MeasureFieldNames(s->measure);
    for (const auto& item : node) {
      std::string field;
      if (!ReadString(source_, item.first, "pass", d_, &field)) continue;
      const MeasureField* f = FindMeasureField(field);
      if (!f || !f->MeasuredBy(s->measure)) {
        d_->Error(source_.Where(item.first), "pass: a " + std::string(MeasureKindName(s->measure)) +
                                                 " measure has no field '" + field + "'" + SuggestName(field, names));
        continue;
      }
      for (const PassBound& b : s->pass) {
        if (b.field == field) d_->Error(source_.Where(item.first), "pass: '" + field + "' bounded twice");
      }
      PassBound bound;
      bound.field = field;
      const std::string what = "pass: " + field;
      if (f->type == MeasureField::Type::kFlag) {
        bool v = false;
        if (ReadBool(source_, item.second, what, d_, &v)) bound.equals = v;
      } else {
        MappingReader range(source_, item.second, what + " (a range {min, max})", d_);
        if (!range.ok()) continue;
        double v = 0;
        if (const YAML::Node n = range.Optional("min"); n.IsDefined() && Number(n, what + ": min", -1e300, 1e300, &v)) {
          bound.min = v;
        }
        if (const YAML::Node n = range.Optional("max"); n.IsDefined() && Number(n, what + ": max", -1e300, 1e300, &v)) {
          bound.max = v;
        }
        if (!bound.min && !bound.max) d_->Error(source_.Where(item.second), what + ": expected min, max or both");
        if (bound.min && bound.max && *bound.min > *bound.max) {
          d_->Error(source_.Where(item.second), what + ": min is above max");
        }
        range.Finish();
      }
      s->pass.push_back(bound);
    }
  }

  const YamlSource& source_;
  const std::vector<const BehaviorLibrary*>& libraries_;
  Diagnostics* d_;
  const BehaviorLibrary* library_ = nullptr;
};

bool Parse(const YamlSource& source, const std::vector<const BehaviorLibrary*>& libraries, Diagnostics* d,
           Scenario* scenario) {
  const int errors_before = d->error_count();
  Scenario s;
  ScenarioReader(source, libraries, d).Read(&s);
  if (d->error_count() > errors_before) return false;
  *scenario = std::move(s);
  return true;
}

}  // namespace

bool ParseScenario(const std::string& file, const std::string& text,
                   const std::vector<const BehaviorLibrary*>& libraries, Diagnostics* diagnostics,
                   Scenario* scenario) {
  YamlSource source;
  if (!ParseYamlSource(file, text, diagnostics, &source)) return false;
  return Parse(source, libraries, diagnostics, scenario);
}

bool LoadScenarioFile(const std::string& path, const std::vector<const BehaviorLibrary*>& libraries,
                      Diagnostics* diagnostics, Scenario* scenario) {
  YamlSource source;
  if (!LoadYamlSource(path, diagnostics, &source)) return false;
  return Parse(source, libraries, diagnostics, scenario);
}

}  // namespace compiler
}  // namespace hmpc
