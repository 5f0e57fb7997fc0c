#include "compiler/class_mirror.h"

#include <algorithm>
#include <cctype>
#include <map>

namespace hmpc {
namespace compiler {
namespace {

bool IsNameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

class Mirror {
 public:
  explicit Mirror(const MirrorSpec& spec) : spec_(spec) {}

  std::string Name(const std::string& name) const { return MirrorName(spec_, name); }

  void Reference(NamedReference* r) const {
    if (!r->name.empty()) r->name = Name(r->name);
  }

  void Expression(ExpressionText* e) const {
    if (e->present) e->text = MirrorExpression(spec_, e->text);
  }

  void Transition(TransitionSpec* t) const {
    if (!t->name.empty()) t->name = Name(t->name);
    t->to = Name(t->to);
    if (!t->enabled_by.empty()) t->enabled_by = Name(t->enabled_by);
    Expression(&t->condition);
    for (AlterationSpec& a : t->alterations) {
      Expression(&a.target);
      Expression(&a.value);
    }
  }

  // The mirror image of `original`'s declaration, named and placed as `mirror`.
  ClassSpec Class(const ClassSpec& original, const ClassSpec& mirror) const {
    ClassSpec c = original;
    c.name = mirror.name;
    c.location = mirror.location;
    c.mirror_of = mirror.mirror_of;
    c.entry = mirror.entry;
    c.abstract = original.abstract || mirror.abstract;
    Reference(&c.extends);
    for (NamedReference& m : c.mixins) Reference(&m);
    for (TermSpec& t : c.terms) {
      t.name = Name(t.name);
      Expression(&t.residual);
    }
    for (TermSpec& t : c.overrides) t.name = Name(t.name);
    for (NamedReference& r : c.removes) Reference(&r);
    for (TransitionSpec& t : c.transitions) Transition(&t);
    for (TransitionSpec& t : c.transition_overrides) Transition(&t);
    for (NamedReference& r : c.transition_removes) Reference(&r);
    return c;
  }

 private:
  const MirrorSpec& spec_;
};

}  // namespace

std::string MirrorName(const MirrorSpec& mirror, const std::string& name) {
  for (const auto& pair : mirror.swaps) {
    if (name.compare(0, pair.first.size(), pair.first) == 0) return pair.second + name.substr(pair.first.size());
    if (name.compare(0, pair.second.size(), pair.second) == 0) return pair.first + name.substr(pair.second.size());
  }
  return name;
}

std::string MirrorExpression(const MirrorSpec& mirror, const std::string& text) {
  std::string out;
  size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    // A number (digits, a decimal point, an exponent) is copied whole, so that 1e5 is not read as a name.
    if (std::isdigit(static_cast<unsigned char>(c))) {
      size_t j = i;
      while (j < text.size() && (IsNameChar(text[j]) || text[j] == '.' ||
                                 ((text[j] == '+' || text[j] == '-') && (text[j - 1] == 'e' || text[j - 1] == 'E')))) {
        j++;
      }
      out += text.substr(i, j - i);
      i = j;
      continue;
    }
    if (!IsNameChar(c)) {
      out += c;
      i++;
      continue;
    }
    size_t j = i;
    while (j < text.size() && IsNameChar(text[j])) j++;
    const std::string name = text.substr(i, j - i);
    size_t next = j;
    while (next < text.size() && text[next] == ' ') next++;
    const bool component = i > 0 && text[i - 1] == '.';
    const bool function = next < text.size() && text[next] == '(';
    if (component || function) {
      out += name;
    } else {
      const std::string mirrored = MirrorName(mirror, name);
      const bool negated = std::find(mirror.negate.begin(), mirror.negate.end(), mirrored) != mirror.negate.end();
      out += negated ? "(-" + mirrored + ")" : mirrored;
    }
    i = j;
  }
  return out;
}

void ExpandMirrors(BehaviorSpec* spec, Diagnostics* diagnostics) {
  std::map<std::string, size_t> index;
  std::vector<std::string> names;
  for (size_t i = 0; i < spec->classes.size(); i++) {
    index[spec->classes[i].name] = i;
    names.push_back(spec->classes[i].name);
  }
  const Mirror mirror(spec->mirror);
  for (ClassSpec& c : spec->classes) {
    if (c.mirror_of.name.empty()) continue;
    const std::string what = "class '" + c.name + "' mirror_of";
    const auto original = index.find(c.mirror_of.name);
    if (original == index.end()) {
      diagnostics->Error(c.mirror_of.location, what + ": unknown class '" + c.mirror_of.name + "'" +
                                                   SuggestName(c.mirror_of.name, names));
      continue;
    }
    const ClassSpec& o = spec->classes[original->second];
    if (!o.mirror_of.name.empty()) {
      diagnostics->Error(c.mirror_of.location, what + ": '" + o.name + "' is itself a mirror (of '" + o.mirror_of.name +
                                                   "'): mirror the class it mirrors");
      continue;
    }
    if (spec->mirror.swaps.empty()) {
      diagnostics->Error(c.mirror_of.location, what + ": the file has no `mirror:` (which prefixes swap, e.g. "
                                                   "mirror: {swap: [[left_, right_]]})");
      continue;
    }
    const bool declares = !c.extends.name.empty() || !c.mixins.empty() || !c.terms.empty() || !c.overrides.empty() ||
                          !c.removes.empty() || !c.transitions.empty() || !c.transition_overrides.empty() ||
                          !c.transition_removes.empty() || c.max_substep > 0;
    if (declares) {
      diagnostics->Error(c.location, "class '" + c.name + "': a mirrored class is all mirror (only mirror_of, abstract, "
                                     "entry and description): put changes in a class that extends it");
      continue;
    }
    c = mirror.Class(o, c);
  }
}

}  // namespace compiler
}  // namespace hmpc
