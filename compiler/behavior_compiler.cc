#include "compiler/behavior_compiler.h"

#include <cctype>
#include <cstdio>
#include <map>
#include <set>

#include "compiler/class_mirror.h"
#include "compiler/class_resolver.h"
#include "compiler/import_resolver.h"
#include "compiler/expression_checker.h"
#include "compiler/model_catalog.h"
#include "compiler/spec_loader.h"
#include "compiler/version.h"
#include "compiler/yaml_source.h"

namespace hmpc {
namespace compiler {

std::string ContentHash(const std::string& bytes) {
  uint64_t hash = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

namespace {

std::string Stem(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = base.find('.');
  if (dot != std::string::npos) base = base.substr(0, dot);
  std::string stem;
  for (char c : base) stem += (std::isalnum(static_cast<unsigned char>(c)) ? c : '_');
  if (stem.empty() || std::isdigit(static_cast<unsigned char>(stem[0]))) stem = "b_" + stem;
  return stem;
}

std::string Directory(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "" : path.substr(0, slash);
}

class Compilation {
 public:
  Compilation(const BehaviorSpec& spec, const ModelCatalog& model, Diagnostics* diagnostics, CompiledBehavior* out)
      : spec_(spec), model_(model), d_(diagnostics), out_(out) {}

  void Run() {
    DeclareParameters();
    DeclareResiduals();
    // Every named residual is checked, used or not, so that its errors show.
    for (const ResidualSpec& r : spec_.residuals) {
      TypedExpression t;
      std::string why;
      ResolveResidual(r.name, &t, &why);
    }
    const std::vector<FlatCost> flat = ResolveClasses(spec_, d_, &unresolved_);
    // A class whose inheritance is broken is no cost, but its own terms' mistakes are its own: they show now.
    for (const ClassSpec& c : spec_.classes) {
      if (!unresolved_.count(c.name)) continue;
      for (const TermSpec& t : c.terms) {
        TypedExpression typed;
        if (t.residual.present) Check(t.residual, "term '" + t.name + "' residual", &typed);
      }
    }
    std::vector<std::string> cost_names, abstract_names;
    for (const FlatCost& c : flat) cost_names.push_back(c.name);
    for (const ClassSpec& c : spec_.classes) {
      if (c.abstract) abstract_names.push_back(c.name);
    }
    cost_names_ = cost_names;
    abstract_names_ = abstract_names;
    for (const FlatCost& c : flat) CompileCost(c);
    // Transitions need every cost's index, so they are compiled once all costs exist.
    for (size_t i = 0; i < flat.size(); i++) CompileTransitions(flat[i], static_cast<int>(i));
    CheckDefaultCost();
    Warnings(flat);
    out_->objects = objects_.objects();
    out_->model_sizes = sizes_;
    out_->residual_dim = 0;
    for (const ResidualSlot& s : out_->slots) out_->residual_dim = std::max(out_->residual_dim, s.offset + s.dim);
    for (CompiledCost& c : out_->costs) {
      c.uses_slot.assign(out_->slots.size(), false);
      for (const CompiledTerm& t : c.terms) c.uses_slot[t.slot] = true;
    }
  }

 private:
  SourceLocation At(const ExpressionText& e, int position) const {
    SourceLocation where = e.location;
    // Positions map onto columns on the expression's first line; later lines are approximate.
    where.column += position;
    return where;
  }

  // Parses and checks `e`; false after reporting an error.
  bool Check(const ExpressionText& e, const std::string& what, TypedExpression* out, bool allow_time = true) {
    std::string error;
    int position = 0;
    const std::unique_ptr<Expression> parsed = ParseExpression(e.text, &error, &position);
    if (!parsed) {
      d_->Error(At(e, position), what + ": syntax error: " + error);
      return false;
    }
    scope_.allow_time_in_cost = allow_time;
    if (!CheckExpression(*parsed, model_, scope_, &objects_, &sizes_, out, &error, &position)) {
      d_->Error(At(e, position), what + ": " + error);
      return false;
    }
    return true;
  }

  bool NameIsReserved(const std::string& name, const SourceLocation& where, const std::string& what) {
    for (const std::string& b : BuiltinNames()) {
      if (b == name) {
        d_->Error(where, what + " '" + name + "' is a built-in name of the expression language; choose another");
        return true;
      }
    }
    for (const std::string& f : BuiltinFunctions()) {
      if (f == name) {
        d_->Error(where, what + " '" + name + "' is a function of the expression language; choose another");
        return true;
      }
    }
    return false;
  }

  void DeclareParameters() {
    int offset = 0;
    for (const ParameterSpec& p : spec_.parameters) {
      if (NameIsReserved(p.name, p.location, "parameter")) continue;
      ParameterDefinition def;
      def.name = p.name;
      def.offset = offset;
      def.value = p.value;
      def.unit = p.unit;
      def.min = p.min;
      def.max = p.max;
      out_->parameters.push_back(def);
      scope_.parameters[p.name] = {p.name, offset, static_cast<int>(p.value.size())};
      offset += static_cast<int>(p.value.size());
    }
    out_->parameter_dim = offset;
  }

  void DeclareResiduals() {
    for (const ResidualSpec& r : spec_.residuals) {
      if (NameIsReserved(r.name, r.location, "residual")) continue;
      if (scope_.parameters.count(r.name)) {
        d_->Error(r.location, "residual '" + r.name + "' has the name of a parameter; names must be unique");
        continue;
      }
      residuals_[r.name] = &r;
      scope_.residual_names.insert(r.name);
    }
    scope_.residual = [this](const std::string& name, TypedExpression* out, std::string* why) {
      referenced_.insert(name);
      return ResolveResidual(name, out, why);
    };
  }

  struct ResidualState {
    int state = 0;  // 0 unvisited, 1 in progress, 2 done, 3 failed
    TypedExpression typed;
  };

  bool ResolveResidual(const std::string& name, TypedExpression* out, std::string* why) {
    ResidualState& s = residual_states_[name];
    if (s.state == 2) {
      *out = s.typed;
      return true;
    }
    if (s.state == 3) {
      *why = "residual '" + name + "' has errors (reported where it is defined)";
      return false;
    }
    if (s.state == 1) {
      *why = "residual '" + name + "' refers to itself (directly or through other residuals)";
      return false;
    }
    s.state = 1;
    const ResidualSpec& spec = *residuals_.at(name);
    const bool allow_time = scope_.allow_time_in_cost;
    TypedExpression typed;
    const bool ok = Check(spec.expression, "residual '" + name + "'", &typed, allow_time);
    scope_.allow_time_in_cost = allow_time;
    ResidualState& after = residual_states_[name];
    if (!ok) {
      after.state = 3;
      *why = "residual '" + name + "' has errors (reported where it is defined)";
      return false;
    }
    after.state = 2;
    after.typed = typed;
    *out = typed;
    return true;
  }

  int SlotFor(const TypedExpression& e, const std::string& label, const std::string& text) {
    for (size_t i = 0; i < out_->slots.size(); i++) {
      if (out_->slots[i].expression.key == e.key) return static_cast<int>(i);
    }
    ResidualSlot slot;
    slot.label = label;
    slot.text = text;
    slot.expression = e;
    slot.dim = e.shape.size();
    slot.offset = 0;
    for (const ResidualSlot& s : out_->slots) slot.offset = std::max(slot.offset, s.offset + s.dim);
    out_->slots.push_back(slot);
    return static_cast<int>(out_->slots.size()) - 1;
  }

  void CompileCost(const FlatCost& flat) {
    CompiledCost cost;
    cost.name = flat.name;
    cost.max_substep = flat.max_substep;
    cost.max_substep_origin = flat.max_substep_origin;
    for (const FlatTerm& f : flat.terms) {
      const TermSpec& t = f.term;
      if (!t.residual.present || !t.norm.present || !t.weight.present) continue;  // reported by the loader
      TypedExpression typed;
      const std::string what = "term '" + t.name + "'";
      if (!Check(t.residual, what + " residual", &typed)) continue;
      CompiledTerm term;
      term.slot = SlotFor(typed, t.name, t.residual.text);
      term.definition.name = t.name;
      term.definition.residual_offset = out_->slots[term.slot].offset;
      term.definition.dim = typed.shape.size();
      term.definition.norm = t.norm.norm;
      term.definition.weight = t.weight.value;
      term.definition.weight_min = t.weight.min;
      term.definition.weight_max = t.weight.max;
      term.definition.origin = f.origin;
      term.overridden_in = f.overridden_in;
      term.dormant = t.dormant;
      cost.terms.push_back(term);
    }
    out_->costs.push_back(cost);
  }

  int CostIndex(const std::string& name) const {
    for (size_t i = 0; i < out_->costs.size(); i++) {
      if (out_->costs[i].name == name) return static_cast<int>(i);
    }
    return -1;
  }

  bool ResolveCostName(const std::string& name, const SourceLocation& where, const std::string& what, int* index) {
    *index = CostIndex(name);
    if (*index >= 0) return true;
    if (unresolved_.count(name)) return false;  // the class's broken inheritance is reported where it is
    for (const std::string& a : abstract_names_) {
      if (a == name) {
        d_->Error(where, what + ": class '" + name + "' is abstract; only a concrete class is a cost" +
                             SuggestName(name, cost_names_));
        return false;
      }
    }
    d_->Error(where, what + ": unknown cost '" + name + "'" + SuggestName(name, cost_names_));
    return false;
  }

  // `enabled_by` names a term of the cost that has the transition (for an inherited transition, of every cost
  // that inherits it), so that the run-time test is one weight of the current cost.
  bool ResolveEnablingTerm(const TransitionSpec& t, const CompiledCost& cost, const std::string& what, int* index) {
    std::vector<std::string> names;
    for (size_t k = 0; k < cost.terms.size(); k++) {
      if (cost.terms[k].definition.name == t.enabled_by) {
        *index = static_cast<int>(k);
        return true;
      }
      names.push_back(cost.terms[k].definition.name);
    }
    d_->Error(t.enabled_by_location, what + ": enabled_by: '" + t.enabled_by + "' is not a term of cost '" + cost.name +
                                         "'" + SuggestName(t.enabled_by, names));
    return false;
  }

  void CompileTransitions(const FlatCost& flat, int cost_index) {
    CompiledCost& cost = out_->costs[cost_index];
    for (const FlatTransition& f : flat.transitions) {
      const TransitionSpec& t = f.transition;
      const std::string what = "transition of '" + flat.name + "' to '" + t.to + "'";
      CompiledTransition c;
      TransitionDefinition& def = c.definition;
      def.from_cost = cost_index;
      def.measure = t.measure;
      def.norm = t.norm;
      def.below = t.below;
      def.threshold = t.threshold;
      def.dwell = t.dwell;
      def.predicted = t.predict;
      def.origin = f.origin;
      def.name = t.name;
      c.overridden_in = f.overridden_in;
      bool ok = !t.to.empty() && ResolveCostName(t.to, t.to_location, what, &def.to_cost);
      if (!t.enabled_by.empty()) ok = ResolveEnablingTerm(t, cost, what, &def.enabled_by_term) && ok;
      if (t.condition.present) {
        def.condition = t.condition.text;
        if (Check(t.condition, what + " condition", &c.condition)) {
          if (c.condition.shape.is_matrix()) {
            d_->Error(t.condition.location, what + ": a condition is a vector, found a " + ShapeName(c.condition.shape));
            ok = false;
          }
          def.condition_dim = c.condition.shape.size();
          if (t.measure == ConditionMeasure::kValue && def.condition_dim != 1) {
            d_->Error(t.measure_location, what + ": norm 'value' takes a scalar condition, found a " +
                                              ShapeName(c.condition.shape) + " (use l2 or max_abs)");
            ok = false;
          }
        } else {
          ok = false;
        }
      }
      for (const AlterationSpec& a : t.alterations) ok = CompileAlteration(a, what, &c) && ok;
      if (!ok) continue;
      def.index = out_->transition_count++;
      out_->max_condition_dim = std::max(out_->max_condition_dim, def.condition_dim);
      cost.transitions.push_back(c);
    }
  }

  bool CompileAlteration(const AlterationSpec& a, const std::string& what, CompiledTransition* transition) {
    std::string error;
    int position = 0;
    const std::unique_ptr<Expression> target = ParseExpression(a.target.text, &error, &position);
    if (!target) {
      d_->Error(At(a.target, position), what + ": alteration target: syntax error: " + error);
      return false;
    }
    CompiledAlteration alteration;
    int dim = 0;
    std::vector<std::string> parameter_names;
    for (const auto& p : scope_.parameters) parameter_names.push_back(p.first);
    if (target->kind == Expression::Kind::kName) {
      const auto named = scope_.parameters.find(target->name);
      const ParameterSymbol* found = named == scope_.parameters.end() ? nullptr : &named->second;
      if (!found) {
        d_->Error(a.target.location, what + ": alteration target '" + target->name +
                                         "' is not a parameter" + SuggestName(target->name, parameter_names) +
                                         " (targets are parameters, mocap_pos(body) and mocap_quat(body))");
        return false;
      }
      alteration.target = CompiledAlteration::Target::kParameter;
      alteration.offset = found->offset;
      dim = found->dim;
    } else if (target->kind == Expression::Kind::kCall && (target->name == "mocap_pos" || target->name == "mocap_quat") &&
               target->args.size() == 1 && target->args[0]->kind == Expression::Kind::kName) {
      const std::string& body = target->args[0]->name;
      const int index = model_.Find(mjOBJ_BODY, body);
      if (index < 0 || !model_.body_is_mocap[index]) {
        const std::vector<std::string> mocap = model_.MocapBodies();
        d_->Error(At(a.target, target->args[0]->position),
                  what + ": '" + body + "' is not a mocap body of the model" +
                      (mocap.empty() ? std::string(" (the model has none)") : SuggestName(body, mocap)));
        return false;
      }
      const bool is_pos = target->name == "mocap_pos";
      alteration.target = is_pos ? CompiledAlteration::Target::kMocapPos : CompiledAlteration::Target::kMocapQuat;
      alteration.object = objects_.Add(mjOBJ_BODY, body, 1);
      dim = is_pos ? 3 : 4;
    } else {
      d_->Error(a.target.location, what + ": alteration target '" + a.target.text +
                                       "' must be a parameter name, mocap_pos(body) or mocap_quat(body)");
      return false;
    }
    if (!Check(a.value, what + " alteration of " + a.target.text, &alteration.value)) return false;
    if (alteration.value.shape.size() != dim || alteration.value.shape.is_matrix()) {
      d_->Error(a.value.location, what + ": " + a.target.text + " has " + std::to_string(dim) +
                                      " values, the expression is a " + ShapeName(alteration.value.shape));
      return false;
    }
    transition->definition.alterations.push_back({a.target.text, a.value.text, dim});
    transition->alterations.push_back(alteration);
    return true;
  }

  void CheckDefaultCost() {
    if (spec_.default_cost.name.empty()) return;
    int index = 0;
    if (ResolveCostName(spec_.default_cost.name, spec_.default_cost.location, "default_cost", &index)) {
      out_->default_cost = spec_.default_cost.name;
    }
  }

  void Warnings(const std::vector<FlatCost>& flat) {
    // With a class unresolved, its transitions and conditions went unchecked: what looks unused or unreached
    // may only follow from that error.
    if (!unresolved_.empty()) return;
    // Costs that no transition reaches and that are not the default are only reachable by the operator.
    std::vector<bool> reached(out_->costs.size(), false);
    const int default_index = CostIndex(out_->default_cost);
    if (default_index >= 0) reached[default_index] = true;
    for (const CompiledCost& c : out_->costs) {
      for (const CompiledTransition& t : c.transitions) reached[t.definition.to_cost] = true;
    }
    for (const ClassSpec& c : spec_.classes) {
      const int index = c.entry ? CostIndex(c.name) : -1;
      if (index >= 0) reached[index] = true;
    }
    // Warnings are about this file: an imported file's costs, terms and residuals are that file's business
    // (imported for some of its classes, its own costs go unreached here by design).
    auto own = [this](const SourceLocation& where) { return where.file == spec_.file; };
    for (size_t i = 0; i < out_->costs.size() && i < flat.size(); i++) {
      if (!reached[i] && own(flat[i].location)) {
        d_->Warning(flat[i].location, "cost '" + flat[i].name +
                                          "' is not the default cost, no transition reaches it, and it is not marked entry: true");
      }
    }
    // Terms whose weight is zero in every cost that has them.
    std::map<std::string, bool> nonzero;
    std::map<std::string, bool> dormant;
    for (const CompiledCost& c : out_->costs) {
      for (const CompiledTerm& t : c.terms) {
        const std::string key = t.definition.origin + "." + t.definition.name;
        nonzero[key] = nonzero[key] || t.definition.weight != 0;
        dormant[key] = dormant[key] || t.dormant;
      }
    }
    for (const ClassSpec& c : spec_.classes) {
      for (const TermSpec& t : c.terms) {
        const std::string key = c.name + "." + t.name;
        if (nonzero.count(key) && !nonzero[key] && !dormant[key] && own(t.location)) {
          d_->Warning(t.location, "term '" + t.name + "' has weight 0 in every cost (if the operator raises it, say dormant: true)");
        }
      }
    }
    for (const ResidualSpec& r : spec_.residuals) {
      const bool used = referenced_.count(r.name) > 0;
      if (!used && own(r.location)) d_->Warning(r.location, "residual '" + r.name + "' is not used by any term, condition or alteration");
    }
  }

  const BehaviorSpec& spec_;
  const ModelCatalog& model_;
  Diagnostics* d_;
  CompiledBehavior* out_;
  NameScope scope_;
  ObjectTable objects_;
  ModelSizes sizes_;
  std::map<std::string, const ResidualSpec*> residuals_;
  std::map<std::string, ResidualState> residual_states_;
  std::vector<std::string> cost_names_, abstract_names_;
  std::set<std::string> unresolved_;  // classes whose inheritance is broken (reported once, at the root)
  std::set<std::string> referenced_;  // residual names that some expression refers to
};

}  // namespace

namespace {

bool CompileSource(const std::string& path, const YamlSource& source, Diagnostics* diagnostics,
                   CompiledBehavior* behavior) {
  const int errors_before = diagnostics->error_count();
  BehaviorSpec spec;
  ReadBehaviorSpec(source, diagnostics, &spec);
  spec.name = Stem(path);
  if (spec.robot.name.empty()) return false;  // reported by the reader; nothing can be checked without a model
  if (diagnostics->Stopped()) return false;  // past the limit, most of what would follow follows from these
  std::string imported_text;
  if (!ResolveImports(&spec, diagnostics, &imported_text)) return false;
  ExpandMirrors(&spec, diagnostics);
  ModelCatalog model;
  std::string error;
  if (!LoadModelCatalog(spec.robot.name, Directory(path), &model, &error)) {
    diagnostics->Error(spec.robot.location, "robot: " + error);
    return false;
  }
  *behavior = CompiledBehavior();
  behavior->name = spec.name;
  behavior->source = path;
  behavior->robot = spec.robot.name;
  behavior->model_path = model.path;
  // The imported files are part of the behavior: a change in one is a new library.
  behavior->content_hash =
      ContentHash(std::string(kCompilerVersion) + '\0' + source.text + '\0' + imported_text + model.text);
  Compilation compilation(spec, model, diagnostics, behavior);
  compilation.Run();
  return diagnostics->error_count() == errors_before;
}

}  // namespace

bool CompileBehaviorText(const std::string& path, std::string text, Diagnostics* diagnostics,
                         CompiledBehavior* behavior) {
  YamlSource source;
  if (!ParseYamlSource(path, std::move(text), diagnostics, &source)) return false;
  return CompileSource(path, source, diagnostics, behavior);
}

bool CompileBehaviorFile(const std::string& path, Diagnostics* diagnostics, CompiledBehavior* behavior) {
  YamlSource source;
  if (!LoadYamlSource(path, diagnostics, &source)) return false;
  return CompileSource(path, source, diagnostics, behavior);
}

}  // namespace compiler
}  // namespace hmpc
