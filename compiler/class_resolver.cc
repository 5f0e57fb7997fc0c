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
      d_->Error(c.extends.name.empty() ? c.location : c.extends.location,
                "class '" + c.name + "': inheritance cycle " + cycle + c.name);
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
    RemoveNamed(c, c.removes, "term", [](const FlatTerm& t) { return t.term.name; }, &flat.terms);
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
    // Mixins: shared groups of terms, after the class's own, each term as its mixin has it.
    for (const NamedReference& m : c.mixins) {
      const auto mixin = index_.find(m.name);
      if (mixin == index_.end()) {
        d_->Error(m.location, "class '" + c.name + "' mixes in unknown class '" + m.name + "'" + SuggestName(m.name, names_));
        ok = false;
        continue;
      }
      if (!spec_.classes[mixin->second].abstract) {
        d_->Error(m.location, "class '" + c.name + "' mixes in '" + m.name + "', a cost: a mixin is an abstract class (abstract: true)");
        ok = false;
        continue;
      }
      chain->push_back(c.name);  // still kVisiting: a mixin that leads back here is a cycle
      const bool mixed = Flatten(mixin->second, chain);
      chain->pop_back();
      if (!mixed) {
        ok = false;
        continue;
      }
      for (const FlatTerm& t : flat_[mixin->second].terms) {
        const int k = find(t.term.name);
        if (k >= 0) {
          d_->Error(m.location, "class '" + c.name + "' mixes in '" + m.name + "', whose term '" + t.term.name +
                                    "' it already has from '" + flat.terms[k].origin + "'");
          continue;
        }
        flat.terms.push_back(t);
      }
    }
    if (!ok) {
      state_[i] = kFailed;
      return false;
    }
    InheritTransitions(c, &flat);
    if (c.max_substep > 0) {
      flat.max_substep = c.max_substep;
      flat.max_substep_origin = c.name;
    }
    flat_[i] = flat;
    state_[i] = kDone;
    return true;
  }

  // `remove` and `remove_transitions`: each name must be inherited (unnamed items, "", are never matched).
  template <typename Item, typename NameOf>
  void RemoveNamed(const ClassSpec& c, const std::vector<NamedReference>& removes, const char* kind, NameOf name_of,
                   std::vector<Item>* items) {
    for (const NamedReference& r : removes) {
      auto found = items->end();
      std::vector<std::string> names;
      for (auto it = items->begin(); it != items->end(); ++it) {
        if (name_of(*it).empty()) continue;
        names.push_back(name_of(*it));
        if (name_of(*it) == r.name) found = it;
      }
      if (found == items->end()) {
        d_->Error(r.location, "class '" + c.name + "' removes " + kind + " '" + r.name + "', which it does not inherit" +
                                  SuggestName(r.name, names));
        continue;
      }
      items->erase(found);
    }
  }

  // The class's own transitions first, then the inherited ones less those it removes, with those it overrides
  // replaced in their place.
  void InheritTransitions(const ClassSpec& c, FlatCost* flat) {
    std::vector<FlatTransition>& inherited = flat->transitions;
    auto find = [&inherited](const std::string& name) {
      for (size_t k = 0; k < inherited.size(); k++) {
        if (inherited[k].transition.name == name) return static_cast<int>(k);
      }
      return -1;
    };
    auto inherited_names = [&inherited]() {
      std::vector<std::string> names;
      for (const FlatTransition& t : inherited) {
        if (!t.transition.name.empty()) names.push_back(t.transition.name);
      }
      return names;
    };
    RemoveNamed(c, c.transition_removes, "transition", [](const FlatTransition& t) { return t.transition.name; },
                &inherited);
    for (const TransitionSpec& o : c.transition_overrides) {
      const int k = find(o.name);
      if (k < 0) {
        d_->Error(o.name_location, "class '" + c.name + "' overrides transition '" + o.name +
                                       "', which it does not inherit" + SuggestName(o.name, inherited_names()));
        continue;
      }
      inherited[k].transition = o;
      inherited[k].overridden_in.push_back(c.name);
    }
    std::vector<FlatTransition> transitions;
    for (const TransitionSpec& t : c.transitions) {
      const int k = t.name.empty() ? -1 : find(t.name);
      if (k >= 0) {
        d_->Error(t.name_location, "class '" + c.name + "' adds transition '" + t.name +
                                       "', which it already inherits from '" + inherited[k].origin +
                                       "'; change it under 'override_transitions', or 'remove_transitions' it first");
        continue;
      }
      transitions.push_back({t, c.name, {}});
    }
    transitions.insert(transitions.end(), inherited.begin(), inherited.end());
    flat->transitions = transitions;
  }

  // A transition to the cost that has it re-enters the cost each time it fires (its time in the cost starts
  // again): mostly an inherited transition to a class that is now this cost.
  void CheckSelfTransitions(const FlatCost& cost) {
    for (const FlatTransition& f : cost.transitions) {
      const TransitionSpec& t = f.transition;
      if (t.to != cost.name || t.restart) continue;
      const std::string which = t.name.empty() ? "a transition" : "transition '" + t.name + "'";
      const std::string fix = f.origin == cost.name
                                  ? "mark it restart: true if re-entering is meant"
                                  : t.name.empty() ? "name it (name: ...) and remove_transitions it in '" + cost.name +
                                                         "', or mark it restart: true if re-entering is meant"
                                                   : "remove_transitions it in '" + cost.name +
                                                         "', or mark it restart: true if re-entering is meant";
      d_->Error(t.to_location, "cost '" + cost.name + "': " + which + " of class '" + f.origin + "' goes to '" +
                                   cost.name + "' itself, so it would re-enter the cost each time it fires; " + fix);
    }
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
        CheckSelfTransitions(flat_[i]);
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
