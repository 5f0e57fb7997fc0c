#include "compiler/spec_loader.h"

#include <cctype>
#include <set>

#include "runtime/util/json_writer.h"

namespace hmpc {
namespace compiler {

bool IsIdentifier(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  if (!std::isalpha(static_cast<unsigned char>(name[0])) && name[0] != '_') return false;
  for (char c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  }
  return true;
}

namespace {

class SpecReader {
 public:
  SpecReader(const YamlSource& source, Diagnostics* diagnostics) : source_(source), d_(diagnostics) {}

  void Read(BehaviorSpec* spec) {
    spec->file = source_.file;
    MappingReader top(source_, source_.root, "behavior file", d_);
    ReadName(top.Required("robot"), "robot", &spec->robot);
    ReadName(top.Required("default_cost"), "default_cost", &spec->default_cost);
    std::string description;
    const YAML::Node description_node = top.Optional("description");
    if (description_node.IsDefined()) ReadString(source_, description_node, "description", d_, &description);
    const YAML::Node mirror = top.Optional("mirror");
    if (mirror.IsDefined()) ReadMirror(mirror, &spec->mirror);
    const YAML::Node imports = top.Optional("imports");
    if (imports.IsDefined()) ReadNames(imports, "imports", "file", &spec->imports);
    const YAML::Node parameters = top.Optional("parameters");
    if (parameters.IsDefined()) ReadParameters(parameters, spec);
    const YAML::Node residuals = top.Optional("residuals");
    if (residuals.IsDefined()) ReadResiduals(residuals, spec);
    const YAML::Node classes = top.Required("classes");
    if (classes.IsDefined()) ReadClasses(classes, spec);
    top.Finish();
  }

 private:
  void ReadName(const YAML::Node& node, const std::string& what, NamedReference* out) {
    if (!node.IsDefined()) return;
    out->location = source_.Where(node);
    ReadString(source_, node, what, d_, &out->name);
  }

  // A string and where it is, when the key is there.
  void ReadPlacedString(const YAML::Node& node, const std::string& what, std::string* value, SourceLocation* where) {
    if (!node.IsDefined()) return;
    *where = source_.Where(node);
    ReadString(source_, node, what, d_, value);
  }

  // `mirror: {swap: [[left_, right_], ...], negate: [NAME, ...]}`.
  void ReadMirror(const YAML::Node& node, MirrorSpec* out) {
    out->location = source_.Where(node);
    MappingReader r(source_, node, "mirror", d_);
    if (!r.ok()) return;
    const YAML::Node swap = r.Required("swap");
    if (swap.IsDefined() && !swap.IsSequence()) {
      d_->Error(source_.Where(swap), "mirror swap: expected a list of [PREFIX, PREFIX] pairs, found " + NodeKind(swap));
    } else if (swap.IsDefined()) {
      for (const YAML::Node& pair : swap) {
        std::string a, b;
        if (!pair.IsSequence() || pair.size() != 2 || !ReadString(source_, pair[0], "mirror swap", d_, &a) ||
            !ReadString(source_, pair[1], "mirror swap", d_, &b) || !IsIdentifier(a) || !IsIdentifier(b) || a == b) {
          d_->Error(source_.Where(pair), "mirror swap: expected a pair of two different name prefixes, e.g. [left_, right_]");
          continue;
        }
        out->swaps.emplace_back(a, b);
      }
    }
    const YAML::Node negate = r.Optional("negate");
    if (negate.IsDefined()) {
      std::vector<NamedReference> names;
      ReadNames(negate, "mirror negate", "residual or parameter", &names);
      for (const NamedReference& n : names) out->negate.push_back(n.name);
    }
    r.Finish();
  }

  // A list of names (`remove`, `remove_transitions`).
  void ReadNames(const YAML::Node& node, const std::string& what, const std::string& kind, std::vector<NamedReference>* out) {
    if (!node.IsSequence()) {
      d_->Error(source_.Where(node), what + ": expected a list of " + kind + " names, found " + NodeKind(node));
      return;
    }
    for (const YAML::Node& item : node) {
      NamedReference ref;
      ReadName(item, what, &ref);
      if (!ref.name.empty()) out->push_back(ref);
    }
  }

  // Iterates a mapping of named entries, checking each key is an identifier.
  template <typename F>
  void ForEachNamed(const YAML::Node& node, const std::string& what, F f) {
    if (!node.IsMap()) {
      d_->Error(source_.Where(node), what + ": expected a mapping of names, found " + NodeKind(node));
      return;
    }
    std::set<std::string> seen;
    for (const auto& item : node) {
      if (!item.first.IsScalar() || !IsIdentifier(item.first.Scalar())) {
        d_->Error(source_.Where(item.first),
                  what + ": '" + (item.first.IsScalar() ? item.first.Scalar() : NodeKind(item.first)) +
                      "' is not a valid name (letters, digits and '_', not starting with a digit)");
        continue;
      }
      const std::string& name = item.first.Scalar();
      if (!seen.insert(name).second) {
        d_->Error(source_.Where(item.first), what + ": '" + name + "' is defined twice");
        continue;
      }
      f(name, source_.Where(item.first), item.second);
    }
  }

  ExpressionText ReadExpression(const YAML::Node& node, const std::string& what) {
    ExpressionText e;
    if (!node.IsDefined()) return e;
    if (!node.IsScalar()) {
      d_->Error(source_.Where(node), what + ": expected an expression (a string), found " + NodeKind(node) +
                                         (node.IsSequence() ? " (quote an expression that starts with '[': \"[a, b]\")" : ""));
      return e;
    }
    e.text = node.Scalar();
    e.location = source_.WhereInScalar(node, 0);
    e.present = true;
    return e;
  }

  void ReadParameters(const YAML::Node& node, BehaviorSpec* spec) {
    ForEachNamed(node, "parameters", [&](const std::string& name, const SourceLocation& where, const YAML::Node& value) {
      ParameterSpec p;
      p.name = name;
      p.location = where;
      const std::string what = "parameter '" + name + "'";
      bool typed = false;
      if (value.IsMap()) {
        MappingReader r(source_, value, what, d_);
        ReadNumbers(source_, r.Required("value"), what + " value", d_, &p.value);
        const YAML::Node type = r.Optional("type");
        if (type.IsDefined()) {
          std::string t;
          if (ReadString(source_, type, what + " type", d_, &t)) {
            typed = true;
            if (t == "scalar") {
              p.type = ParameterType::kScalar;
            } else if (t == "vector") {
              p.type = ParameterType::kVector;
            } else if (t == "position") {
              p.type = ParameterType::kPosition;
            } else {
              d_->Error(source_.Where(type), what + ": unknown type '" + t + "'; valid: scalar, vector, position");
              typed = false;
            }
          }
        }
        const YAML::Node unit = r.Optional("unit");
        if (unit.IsDefined()) ReadString(source_, unit, what + " unit", d_, &p.unit);
        const YAML::Node min = r.Optional("min"), max = r.Optional("max");
        if (min.IsDefined()) ReadNumber(source_, min, what + " min", d_, &p.min);
        if (max.IsDefined()) ReadNumber(source_, max, what + " max", d_, &p.max);
        std::string description;
        const YAML::Node desc = r.Optional("description");
        if (desc.IsDefined()) ReadString(source_, desc, what + " description", d_, &description);
        r.Finish();
      } else {
        ReadNumbers(source_, value, what, d_, &p.value);
      }
      if (!typed) p.type = p.value.size() == 1 ? ParameterType::kScalar : ParameterType::kVector;
      if (p.type == ParameterType::kScalar && p.value.size() != 1) {
        d_->Error(where, what + ": a scalar has one value, found " + std::to_string(p.value.size()));
      }
      if (p.type == ParameterType::kPosition && p.value.size() != 3) {
        d_->Error(where, what + ": a position has three values (x, y, z), found " + std::to_string(p.value.size()));
      }
      if (!(p.min <= p.max)) d_->Error(where, what + ": min is larger than max");
      for (double v : p.value) {
        if (v < p.min || v > p.max) {
          d_->Error(where, what + ": value " + FormatNumber(v) + (v < p.min ? " is below min " + FormatNumber(p.min)
                                                                             : " is above max " + FormatNumber(p.max)));
          break;
        }
      }
      spec->parameters.push_back(p);
    });
  }

  void ReadResiduals(const YAML::Node& node, BehaviorSpec* spec) {
    ForEachNamed(node, "residuals", [&](const std::string& name, const SourceLocation& where, const YAML::Node& value) {
      ResidualSpec r;
      r.name = name;
      r.location = where;
      r.expression = ReadExpression(value, "residual '" + name + "'");
      if (r.expression.present) spec->residuals.push_back(r);
    });
  }

  NormSpec ReadNorm(const YAML::Node& node, const std::string& what) {
    NormSpec n;
    n.location = source_.Where(node);
    std::string type_name;
    if (node.IsMap()) {
      MappingReader r(source_, node, what + " norm", d_);
      // A fresh node: assigning to a YAML::Node would overwrite the document's node it refers to.
      const YAML::Node type_node = r.Required("type");
      if (!type_node.IsDefined() || !ReadString(source_, type_node, what + " norm type", d_, &type_name)) return n;
      if (!NormTypeFromName(type_name, &n.norm.type)) {
        d_->Error(source_.Where(type_node), what + ": unknown norm '" + type_name + "'" + SuggestName(type_name, AllNormNames()));
        return n;
      }
      const std::vector<std::string> names = NormParameterNames(n.norm.type);
      bool complete = true;
      for (size_t i = 0; i < names.size(); i++) {
        const YAML::Node v = r.Required(names[i]);
        complete = v.IsDefined() &&
                   ReadNumber(source_, v, what + " norm parameter " + names[i], d_, &n.norm.parameter[i]) && complete;
      }
      r.Finish();
      if (!complete) return n;
    } else {
      if (!ReadString(source_, node, what + " norm", d_, &type_name)) return n;
      if (!NormTypeFromName(type_name, &n.norm.type)) {
        d_->Error(source_.Where(node), what + ": unknown norm '" + type_name + "'" + SuggestName(type_name, AllNormNames()));
        return n;
      }
      const std::vector<std::string> names = NormParameterNames(n.norm.type);
      if (!names.empty()) {
        std::string list;
        for (const std::string& p : names) list += " " + p + ": ...,";
        list.pop_back();
        d_->Error(source_.Where(node), what + ": norm " + type_name + " has parameters; write {type: " + type_name + "," + list + "}");
        return n;
      }
    }
    std::string why;
    if (!ValidateNorm(n.norm, &why)) {
      d_->Error(source_.Where(node), what + ": " + why);
      return n;
    }
    n.present = true;
    return n;
  }

  WeightSpec ReadWeight(const YAML::Node& node, const std::string& what) {
    WeightSpec w;
    w.location = source_.Where(node);
    bool has_max = false;
    if (node.IsMap()) {
      MappingReader r(source_, node, what + " weight", d_);
      const YAML::Node value = r.Required("value");
      if (value.IsDefined() && !ReadNumber(source_, value, what + " weight value", d_, &w.value)) return w;
      const YAML::Node min = r.Optional("min"), max = r.Optional("max");
      if (min.IsDefined() && !ReadNumber(source_, min, what + " weight min", d_, &w.min)) return w;
      if (max.IsDefined()) {
        if (!ReadNumber(source_, max, what + " weight max", d_, &w.max)) return w;
        has_max = true;
      }
      r.Finish();
      if (!value.IsDefined()) return w;
    } else if (!ReadNumber(source_, node, what + " weight", d_, &w.value)) {
      return w;
    }
    if (!has_max && w.value > w.max) {
      d_->Error(w.location, what + ": weight " + FormatNumber(w.value) +
                                " is above the default maximum 1e4; give {value: ..., max: ...}");
      return w;
    }
    if (w.min < 0) {
      d_->Error(w.location, what + ": weights cannot be negative (min " + FormatNumber(w.min) + ")");
      return w;
    }
    if (!(w.min <= w.value && w.value <= w.max)) {
      d_->Error(w.location, what + ": weight " + FormatNumber(w.value) + " is outside its range [" +
                                FormatNumber(w.min) + ", " + FormatNumber(w.max) + "]");
      return w;
    }
    w.present = true;
    return w;
  }

  void ReadTerms(const YAML::Node& node, const std::string& class_name, bool overriding, std::vector<TermSpec>* out) {
    const std::string section = "class '" + class_name + "' " + (overriding ? "override" : "terms");
    ForEachNamed(node, section, [&](const std::string& name, const SourceLocation& where, const YAML::Node& value) {
      TermSpec t;
      t.name = name;
      t.location = where;
      const std::string what = "term '" + name + "'";
      MappingReader r(source_, value, what, d_);
      if (!r.ok()) return;
      const YAML::Node residual = overriding ? YAML::Node(YAML::NodeType::Undefined) : r.Required("residual");
      const YAML::Node norm = overriding ? r.Optional("norm") : r.Required("norm");
      const YAML::Node weight = overriding ? r.Optional("weight") : r.Required("weight");
      const YAML::Node dormant = r.Optional("dormant");
      if (residual.IsDefined()) t.residual = ReadExpression(residual, what + " residual");
      if (norm.IsDefined()) t.norm = ReadNorm(norm, what);
      if (weight.IsDefined()) t.weight = ReadWeight(weight, what);
      if (dormant.IsDefined()) ReadBool(source_, dormant, what + " dormant", d_, &t.dormant);
      if (overriding && !norm.IsDefined() && !weight.IsDefined() && !dormant.IsDefined()) {
        d_->Error(where, what + ": an override changes norm, weight or dormant; none given");
      }
      r.Finish();
      out->push_back(t);
    });
  }

  void ReadTransitions(const YAML::Node& node, const std::string& class_name, std::vector<TransitionSpec>* out) {
    if (!node.IsSequence()) {
      d_->Error(source_.Where(node), "class '" + class_name + "' transitions: expected a list (they are tried in order), found " +
                                         NodeKind(node));
      return;
    }
    int number = 0;
    std::set<std::string> names;
    for (const YAML::Node& item : node) {
      number++;
      TransitionSpec t;
      if (!ReadTransition(item, "class '" + class_name + "' transition " + std::to_string(number), true, &t)) continue;
      if (!t.name.empty() && !names.insert(t.name).second) {
        d_->Error(t.name_location, "class '" + class_name + "': two transitions are named '" + t.name + "'");
      }
      out->push_back(t);
    }
  }

  // `override_transitions: {NAME: TRANSITION}`: the transition is whole, its name the key.
  void ReadTransitionOverrides(const YAML::Node& node, const std::string& class_name, std::vector<TransitionSpec>* out) {
    const std::string what = "class '" + class_name + "' override_transitions";
    ForEachNamed(node, what, [&](const std::string& name, const SourceLocation& where, const YAML::Node& value) {
      TransitionSpec t;
      if (!ReadTransition(value, what + " '" + name + "'", false, &t)) return;
      t.name = name;
      t.name_location = where;
      out->push_back(t);
    });
  }

  // One transition; `named` says whether it may carry `name:` (in a list) or takes it from its key.
  bool ReadTransition(const YAML::Node& item, const std::string& what, bool named, TransitionSpec* t) {
    t->location = source_.Where(item);
    MappingReader r(source_, item, what, d_);
    if (!r.ok()) return false;
    if (named) {
      const YAML::Node name = r.Optional("name");
      if (name.IsDefined()) {
        t->name_location = source_.Where(name);
        if (ReadString(source_, name, what + " name", d_, &t->name) && !IsIdentifier(t->name)) {
          d_->Error(t->name_location, what + ": '" + t->name +
                                          "' is not a valid name (letters, digits and '_', not starting with a digit)");
          t->name.clear();
        }
      }
    }
    const YAML::Node restart = r.Optional("restart");
    if (restart.IsDefined()) ReadBool(source_, restart, what + " restart", d_, &t->restart);
    ReadPlacedString(r.Required("to"), what + " to", &t->to, &t->to_location);
    const YAML::Node when = r.Optional("when");
    const YAML::Node after = r.Optional("after");
    const YAML::Node alter = r.Optional("alter");
    const YAML::Node predict = r.Optional("predict");
    if (predict.IsDefined()) ReadBool(source_, predict, what + " predict", d_, &t->predict);
    ReadPlacedString(r.Optional("enabled_by"), what + " enabled_by", &t->enabled_by, &t->enabled_by_location);
    if (after.IsDefined() && ReadNumber(source_, after, what + " after", d_, &t->dwell) && t->dwell < 0) {
      d_->Error(source_.Where(after), what + ": 'after' is a time in seconds, it cannot be negative");
    }
    if (!when.IsDefined() && !after.IsDefined()) {
      d_->Error(t->location, what + ": needs 'when' (a condition), 'after' (seconds in the cost), or both");
    }
    if (when.IsDefined()) ReadCondition(when, what, t);
    if (alter.IsDefined()) {
      if (!alter.IsMap()) {
        d_->Error(source_.Where(alter), what + " alter: expected a mapping of target: expression, found " + NodeKind(alter));
      } else {
        for (const auto& a : alter) {
          AlterationSpec s;
          s.target = ReadExpression(a.first, what + " alteration target");
          s.value = ReadExpression(a.second, what + " alteration value");
          if (s.target.present && s.value.present) t->alterations.push_back(s);
        }
      }
    }
    r.Finish();
    return true;
  }

  void ReadCondition(const YAML::Node& node, const std::string& what, TransitionSpec* t) {
    MappingReader r(source_, node, what + " when", d_);
    if (!r.ok()) return;
    t->condition = ReadExpression(r.Required("residual"), what + " residual");
    const YAML::Node measure = r.Optional("norm");
    t->measure_location = source_.Where(node);
    if (measure.IsDefined()) {
      t->measure_location = source_.Where(measure);
      if (measure.IsScalar() && ConditionMeasureFromName(measure.Scalar(), &t->measure)) {
        // l2, max_abs or value: measured as named
      } else if (measure.IsScalar() && !measure.Scalar().empty()) {
        NormType type;
        if (!NormTypeFromName(measure.Scalar(), &type)) {
          std::vector<std::string> valid = ConditionMeasureNames();
          for (const std::string& n : AllNormNames()) valid.push_back(n);
          d_->Error(source_.Where(measure), what + ": unknown condition norm '" + measure.Scalar() + "'" +
                                                SuggestName(measure.Scalar(), valid));
        } else {
          const NormSpec n = ReadNorm(measure, what);
          t->measure = ConditionMeasure::kNorm;
          t->norm = n.norm;
        }
      } else {
        const NormSpec n = ReadNorm(measure, what);
        t->measure = ConditionMeasure::kNorm;
        t->norm = n.norm;
      }
    }
    const YAML::Node below = r.Optional("below"), above = r.Optional("above");
    if (below.IsDefined() == above.IsDefined()) {
      d_->Error(source_.Where(node), what + ": give exactly one of 'below' and 'above' (the threshold)");
    } else {
      t->below = below.IsDefined();
      ReadNumber(source_, t->below ? below : above, what + (t->below ? " below" : " above"), d_, &t->threshold);
    }
    r.Finish();
  }

  // How finely the planner must integrate the dynamics in this cost (spec/behavior.md, "Classes and terms").
  void ReadPlanning(const YAML::Node& node, const std::string& what, ClassSpec* c) {
    MappingReader r(source_, node, what + " planning", d_);
    if (!r.ok()) return;
    const YAML::Node substep = r.Required("max_substep");
    double value = 0;
    if (substep.IsDefined() && ReadNumber(source_, substep, what + " planning max_substep", d_, &value)) {
      if (!(value > 0 && value <= kMaxCostSubstep)) {
        d_->Error(source_.Where(substep), what + " planning max_substep: expected seconds in (0, " +
                                              JsonNumber(kMaxCostSubstep) + "], found " + substep.Scalar());
      } else {
        c->max_substep = value;
      }
    }
    r.Finish();
  }

  void ReadClasses(const YAML::Node& node, BehaviorSpec* spec) {
    ForEachNamed(node, "classes", [&](const std::string& name, const SourceLocation& where, const YAML::Node& value) {
      ClassSpec c;
      c.name = name;
      c.location = where;
      const std::string what = "class '" + name + "'";
      MappingReader r(source_, value, what, d_);
      if (!r.ok()) return;
      const YAML::Node extends = r.Optional("extends");
      if (extends.IsDefined()) ReadName(extends, what + " extends", &c.extends);
      const YAML::Node mirror_of = r.Optional("mirror_of");
      if (mirror_of.IsDefined()) ReadName(mirror_of, what + " mirror_of", &c.mirror_of);
      const YAML::Node mixins = r.Optional("mixins");
      if (mixins.IsDefined()) ReadNames(mixins, what + " mixins", "class", &c.mixins);
      const YAML::Node abstract = r.Optional("abstract");
      if (abstract.IsDefined()) ReadBool(source_, abstract, what + " abstract", d_, &c.abstract);
      const YAML::Node entry = r.Optional("entry");
      if (entry.IsDefined()) ReadBool(source_, entry, what + " entry", d_, &c.entry);
      std::string description;
      const YAML::Node desc = r.Optional("description");
      if (desc.IsDefined()) ReadString(source_, desc, what + " description", d_, &description);
      const YAML::Node terms = r.Optional("terms");
      if (terms.IsDefined() && !terms.IsNull()) ReadTerms(terms, name, false, &c.terms);
      const YAML::Node overrides = r.Optional("override");
      if (overrides.IsDefined()) ReadTerms(overrides, name, true, &c.overrides);
      const YAML::Node removes = r.Optional("remove");
      if (removes.IsDefined()) ReadNames(removes, what + " remove", "term", &c.removes);
      const YAML::Node transitions = r.Optional("transitions");
      if (transitions.IsDefined()) ReadTransitions(transitions, name, &c.transitions);
      const YAML::Node transition_overrides = r.Optional("override_transitions");
      if (transition_overrides.IsDefined()) ReadTransitionOverrides(transition_overrides, name, &c.transition_overrides);
      const YAML::Node transition_removes = r.Optional("remove_transitions");
      if (transition_removes.IsDefined()) {
        ReadNames(transition_removes, what + " remove_transitions", "transition", &c.transition_removes);
      }
      const YAML::Node planning = r.Optional("planning");
      if (planning.IsDefined()) ReadPlanning(planning, what, &c);
      r.Finish();
      spec->classes.push_back(c);
    });
  }

  const YamlSource& source_;
  Diagnostics* d_;
};

}  // namespace

bool ReadBehaviorSpec(const YamlSource& source, Diagnostics* diagnostics, BehaviorSpec* spec) {
  const int errors_before = diagnostics->error_count();
  SpecReader reader(source, diagnostics);
  reader.Read(spec);
  return diagnostics->error_count() == errors_before;
}

}  // namespace compiler
}  // namespace hmpc
