#include "compiler/explain.h"

#include <algorithm>
#include <cstdio>

#include "compiler/diagnostics.h"
#include "runtime/util/json_writer.h"

namespace hmpc {
namespace compiler {
namespace {


std::string Pad(const std::string& s, size_t width) { return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' '); }

std::string Origin(const CompiledTerm& t) {
  std::string origin = t.definition.origin;
  for (const std::string& c : t.overridden_in) origin += ", changed in " + c;
  return origin;
}

}  // namespace

std::string DescribeNorm(const Norm& norm) {
  const std::vector<std::string> names = NormParameterNames(norm.type);
  std::string s = NormName(norm.type);
  if (names.empty()) return s;
  s += "(";
  for (size_t i = 0; i < names.size(); i++) s += (i ? ", " : "") + names[i] + "=" + FormatNumber(norm.parameter[i]);
  return s + ")";
}

std::string EnablingTermName(const CompiledCost& cost, const TransitionDefinition& t) {
  return t.enabled_by_term >= 0 ? cost.terms[t.enabled_by_term].definition.name : std::string();
}

std::string DescribeCondition(const CompiledCost& cost, const TransitionDefinition& t) {
  std::string s;
  if (t.condition_dim > 0) {
    const std::string measure = t.measure == ConditionMeasure::kNorm ? DescribeNorm(t.norm) : ConditionMeasureName(t.measure);
    s = measure + "(" + t.condition + ") " + (t.below ? "below " : "above ") + FormatNumber(t.threshold);
  }
  if (t.dwell > 0) s += (s.empty() ? "" : ", ") + std::string("after ") + FormatNumber(t.dwell) + " s in the cost";
  if (!t.predicted) s += ", not predicted in the horizon";
  if (t.enabled_by_term >= 0) s += ", while " + EnablingTermName(cost, t) + " weighs more than 0";
  return s;
}

std::string ExplainCostText(const CompiledBehavior& b, int index) {
  const CompiledCost& cost = b.costs[index];
  std::string out = "cost '" + cost.name + "' of " + b.source + " (robot " + b.robot + ", hash " + b.content_hash + ")\n";
  int rows = 0;
  for (const CompiledTerm& t : cost.terms) rows += t.definition.dim;
  out += FormatNumber(static_cast<double>(cost.terms.size())) + " terms, " + FormatNumber(rows) + " residual rows (of " +
         FormatNumber(b.residual_dim) + " in the library)\n";
  if (cost.max_substep > 0) {
    out += "planned with dynamics substeps of at most " + FormatNumber(cost.max_substep) + " s  (from " +
           cost.max_substep_origin + ")\n";
  }
  out += "\n";
  size_t name_width = 4, origin_width = 4, norm_width = 4;
  for (const CompiledTerm& t : cost.terms) {
    name_width = std::max(name_width, t.definition.name.size());
    origin_width = std::max(origin_width, Origin(t).size());
    norm_width = std::max(norm_width, DescribeNorm(t.definition.norm).size());
  }
  out += Pad("term", name_width + 1) + Pad("from", origin_width + 1) + Pad("dim", 4) + Pad("norm", norm_width + 1) +
         "weight [min, max]   residual\n";
  for (const CompiledTerm& t : cost.terms) {
    const TermDefinition& d = t.definition;
    std::string weight = FormatNumber(d.weight) + " [" + FormatNumber(d.weight_min) + ", " + FormatNumber(d.weight_max) + "]";
    if (t.dormant) weight += " dormant";
    out += Pad(d.name, name_width + 1) + Pad(Origin(t), origin_width + 1) + Pad(FormatNumber(d.dim), 4) +
           Pad(DescribeNorm(d.norm), norm_width + 1) + Pad(weight, 20) + b.slots[t.slot].text + "\n";
  }
  out += "\ntransitions, tried in this order (the first that fires wins):\n";
  if (cost.transitions.empty()) out += "  none\n";
  int number = 1;
  for (const CompiledTransition& ct : cost.transitions) {
    const TransitionDefinition& t = ct.definition;
    std::string from = "from " + t.origin;
    for (const std::string& c : ct.overridden_in) from += ", overridden in " + c;
    out += "  " + FormatNumber(number++) + ". " + (t.name.empty() ? "" : "'" + t.name + "' ") + "to '" +
           b.costs[t.to_cost].name + "' when " + DescribeCondition(cost, t) + "  (" + from + ")\n";
    // Alterations are simultaneous: every value is computed from the state and parameters before the switch.
    if (!t.alterations.empty()) out += "       sets, all from the state before the switch:\n";
    for (const AlterationDefinition& a : t.alterations) out += "         " + a.target + " = " + a.expression + "\n";
  }
  return out;
}

std::string ExplainCostJson(const CompiledBehavior& b, int index) {
  const CompiledCost& cost = b.costs[index];
  std::vector<std::string> terms, transitions;
  for (const CompiledTerm& t : cost.terms) {
    const TermDefinition& d = t.definition;
    JsonObject o;
    std::vector<std::string> overridden;
    for (const std::string& c : t.overridden_in) overridden.push_back(JsonQuote(c));
    o.Add("name", d.name)
        .Add("origin", d.origin)
        .AddRaw("overridden_in", overridden)
        .Add("residual", b.slots[t.slot].text)
        .Add("dim", d.dim)
        .Add("rows", std::vector<double>{static_cast<double>(d.residual_offset), static_cast<double>(d.residual_offset + d.dim)})
        .Add("norm", NormName(d.norm.type))
        .Add("norm_parameters", std::vector<double>(d.norm.parameter.begin(), d.norm.parameter.end()))
        .Add("weight", d.weight)
        .Add("weight_min", d.weight_min)
        .Add("weight_max", d.weight_max)
        .Add("dormant", t.dormant);
    terms.push_back(o.str());
  }
  for (const CompiledTransition& ct : cost.transitions) {
    const TransitionDefinition& t = ct.definition;
    std::vector<std::string> alterations;
    for (const AlterationDefinition& a : t.alterations) {
      JsonObject o;
      o.Add("target", a.target).Add("value", a.expression).Add("dim", a.dim);
      alterations.push_back(o.str());
    }
    std::vector<std::string> overridden;
    for (const std::string& c : ct.overridden_in) overridden.push_back(JsonQuote(c));
    JsonObject o;
    o.Add("to", b.costs[t.to_cost].name)
        .Add("condition", t.condition)
        .Add("condition_dim", t.condition_dim)
        .Add("measure", t.measure == ConditionMeasure::kNorm ? DescribeNorm(t.norm) : ConditionMeasureName(t.measure))
        .Add("comparison", t.below ? "below" : "above")
        .Add("threshold", t.threshold)
        .Add("after_s", t.dwell)
        .Add("predicted", t.predicted)
        .Add("enabled_by", EnablingTermName(cost, t))
        .Add("origin", t.origin)
        .Add("name", t.name)
        .AddRaw("overridden_in", overridden)
        .AddRaw("alterations", alterations);
    transitions.push_back(o.str());
  }
  JsonObject o;
  o.Add("cost", cost.name)
      .Add("file", b.source)
      .Add("robot", b.robot)
      .Add("content_hash", b.content_hash)
      .Add("max_substep_s", cost.max_substep)
      .Add("max_substep_origin", cost.max_substep_origin)
      .AddRaw("terms", terms)
      .AddRaw("transitions", transitions);
  return o.str();
}

}  // namespace compiler
}  // namespace hmpc
