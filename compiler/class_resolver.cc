#include "compiler/class_resolver.h"

#include <map>

namespace hmpc {
namespace compiler {
namespace {

class Resolver {
 public:
  Resolver(const BehaviorSpec& spec, Diagnostics* diagnostics) : spec_(spec), d_(diagnostics) {
    for (size_t i = 0; i < spec.classes.size(); i++) {
      index_[spec.classes[i].name] = static_cast<int>(i);
      names_.push_back(spec.classes[i].name);
    }
    state_.assign(spec.classes.size(), kUnvisited);
    flat_.resize(spec.classes.size());
  }

  // The flattened class `i`; false when it (or an ancestor) cannot be resolved.
  bool Flatten(int i, std::vector<std::string>* chain) {
    if (state_[i] == kDone) return true;
    if (state_[i] == kFailed) return false;
    const ClassSpec& c = spec_.classes[i];
    if (state_[i] == kVisiting) {
      std::string cycle;
      bool in_cycle = false;
      for (const std::string& n : *chain) {
        in_cycle = in_cycle || n == c.name;
        if (in_cycle) cycle += n + " -> ";
      }
      d_->Error(c.extends.location, "class '" + c.name + "': inheritance cycle " + cycle + c.name);
      state_[i] = kFailed;
      return false;
    }
    state_[i] = kVisiting;
    chain->push_back(c.name);
    FlatCost flat;
    flat.name = c.name;
    flat.location = c.location;
    bool ok = true;
    if (!c.extends.name.empty()) {
      const auto parent = index_.find(c.extends.name);
      if (parent == index_.end()) {
        d_->Error(c.extends.location, "class '" + c.name + "' extends unknown class '" + c.extends.name + "'" +
                                          SuggestName(c.extends.name, names_));
        ok = false;
      } else if (!Flatten(parent->second, chain)) {
        ok = false;
      } else {
        flat = flat_[parent->second];
        flat.name = c.name;
        flat.location = c.location;
      }
    }
    chain->pop_back();
    if (!ok) {
      state_[i] = kFailed;
      return false;
    }

    auto find = [&flat](const std::string& term) {
      for (size_t k = 0; k < flat.terms.size(); k++) {
        if (flat.terms[k].term.name == term) return static_cast<int>(k);
      }
      return -1;
    };
    auto inherited_names = [&flat]() {
      std::vector<std::string> names;
      for (const FlatTerm& t : flat.terms) names.push_back(t.term.name);
      return names;
    };
    for (const NamedReference& r : c.removes) {
      const int k = find(r.name);
      if (k < 0) {
        d_->Error(r.location, "class '" + c.name + "' removes term '" + r.name + "', which it does not inherit" +
                                  SuggestName(r.name, inherited_names()));
        continue;
      }
      flat.terms.erase(flat.terms.begin() + k);
    }
    for (const TermSpec& o : c.overrides) {
      const int k = find(o.name);
      if (k < 0) {
        d_->Error(o.location, "class '" + c.name + "' overrides term '" + o.name + "', which it does not inherit" +
                                  SuggestName(o.name, inherited_names()));
        continue;
      }
      FlatTerm& t = flat.terms[k];
      if (o.norm.present) t.term.norm = o.norm;
      if (o.weight.present) t.term.weight = o.weight;
      if (o.dormant) t.term.dormant = true;
      t.overridden_in.push_back(c.name);
    }
    for (const TermSpec& term : c.terms) {
      const int k = find(term.name);
      if (k >= 0) {
        d_->Error(term.location, "class '" + c.name + "' adds term '" + term.name + "', which it already inherits from '" +
                                     flat.terms[k].origin + "'; change it under 'override', or 'remove' it first");
        continue;
      }
      flat.terms.push_back({term, c.name, {}});
    }
    std::vector<FlatTransition> transitions;
    for (const TransitionSpec& t : c.transitions) transitions.push_back({t, c.name});
    transitions.insert(transitions.end(), flat.transitions.begin(), flat.transitions.end());
    flat.transitions = transitions;
    if (c.max_substep > 0) {
      flat.max_substep = c.max_substep;
      flat.max_substep_origin = c.name;
    }
    flat_[i] = flat;
    state_[i] = kDone;
    return true;
  }

  std::vector<FlatCost> Run(std::set<std::string>* unresolved) {
    std::vector<FlatCost> costs;
    for (size_t i = 0; i < spec_.classes.size(); i++) {
      std::vector<std::string> chain;
      const bool ok = Flatten(static_cast<int>(i), &chain);
      if (!ok) unresolved->insert(spec_.classes[i].name);
      if (ok && !spec_.classes[i].abstract) {
        if (flat_[i].terms.empty()) {
          d_->Error(spec_.classes[i].location, "cost '" + spec_.classes[i].name +
                                                   "' has no terms (declare some, or mark the class abstract: true)");
        }
        costs.push_back(flat_[i]);
      }
    }
    return costs;
  }

 private:
  enum State { kUnvisited, kVisiting, kDone, kFailed };
  const BehaviorSpec& spec_;
  Diagnostics* d_;
  std::map<std::string, int> index_;
  std::vector<std::string> names_;
  std::vector<State> state_;
  std::vector<FlatCost> flat_;
};

}  // namespace

std::vector<FlatCost> ResolveClasses(const BehaviorSpec& spec, Diagnostics* diagnostics,
                                     std::set<std::string>* unresolved) {
  Resolver resolver(spec, diagnostics);
  return resolver.Run(unresolved);
}

}  // namespace compiler
}  // namespace hmpc
