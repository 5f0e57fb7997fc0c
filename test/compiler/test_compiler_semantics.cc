// What the compiler makes of a valid spec: inheritance, expression shapes, the residual layout, transitions,
// and deterministic output.
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "compiler/class_mirror.h"
#include "compiler/code_generator.h"
#include "compiler/explain.h"
#include "test/fixtures/compiler_fixtures.h"

namespace hmpc {
namespace {

const compiler::CompiledCost& Cost(const compiler::CompiledBehavior& b, const std::string& name) {
  for (const compiler::CompiledCost& c : b.costs) {
    if (c.name == name) return c;
  }
  FAIL("no cost " << name);
  throw std::logic_error("unreachable");
}

std::vector<std::string> TermNames(const compiler::CompiledCost& c) {
  std::vector<std::string> names;
  for (const compiler::CompiledTerm& t : c.terms) names.push_back(t.definition.name);
  return names;
}

const char* const kHierarchy =
    "robot: humanoid/humanoid.xml\n"
    "default_cost: leaf\n"
    "classes:\n"
    "  root:\n"
    "    abstract: true\n"
    "    terms:\n"
    "      torque: {residual: ctrl, norm: quadratic, weight: 1}\n"
    "      velocity: {residual: qvel, norm: quadratic, weight: 2}\n"
    "      height: {residual: pos(torso).z - 1.2, norm: {type: smooth_abs, a: 0.1}, weight: 3}\n"
    "    transitions:\n"
    "      - {to: leaf, after: 5, predict: false, restart: true}\n"  // leaf inherits it: a restart, meant
    "  middle:\n"
    "    extends: root\n"
    "    abstract: true\n"
    "    override:\n"
    "      velocity: {weight: 20}\n"
    "    remove: [torque]\n"
    "    terms:\n"
    "      head: {residual: pos(head).xy, norm: quadratic, weight: 4}\n"
    "    transitions:\n"
    "      - {to: other, after: 1}\n"
    "  leaf:\n"
    "    extends: middle\n"
    "    override:\n"
    "      height: {norm: {type: cosh, a: 0.5}}\n"
    "      velocity: {weight: {value: 30, min: 1, max: 50}}\n"
    "    terms:\n"
    "      torque: {residual: ctrl, norm: quadratic, weight: 7}\n"
    "    transitions:\n"
    "      - to: other\n"
    "        when: {residual: time_in_cost, norm: value, above: 0.5}\n"
    "  other:\n"
    "    extends: root\n";

// A spec the compiler must refuse, and what its error says.
struct RefusedSpec {
  std::string yaml;
  const char* message;
};

void CheckRefused(const std::vector<RefusedSpec>& cases) {
  for (const RefusedSpec& c : cases) {
    const test::CompileResult r = test::CompileSpec(c.yaml);
    INFO(c.yaml << "\n" << r.text());
    CHECK_FALSE(r.ok);
    CHECK(r.text().find(c.message) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("inheritance: overrides, removals and additions over several levels", "[compiler]") {
  const test::CompileResult r = test::CompileSpec(kHierarchy);
  INFO(r.text());
  REQUIRE(r.ok);
  // Abstract classes are not costs.
  REQUIRE(r.behavior.costs.size() == 2);
  const compiler::CompiledCost& leaf = Cost(r.behavior, "leaf");
  // The parent's order, the removed term gone, additions appended level by level.
  CHECK(TermNames(leaf) == std::vector<std::string>{"velocity", "height", "head", "torque"});
  const TermDefinition& velocity = leaf.terms[0].definition;
  CHECK(velocity.weight == 30);
  CHECK(velocity.weight_min == 1);
  CHECK(velocity.weight_max == 50);
  CHECK(velocity.origin == "root");
  CHECK(leaf.terms[0].overridden_in == std::vector<std::string>{"middle", "leaf"});
  const TermDefinition& height = leaf.terms[1].definition;
  CHECK(height.norm.type == NormType::kCosh);
  CHECK(height.norm.parameter[0] == 0.5);
  CHECK(height.weight == 3);  // the norm was overridden, the weight kept
  CHECK(leaf.terms[2].definition.origin == "middle");
  CHECK(leaf.terms[3].definition.origin == "leaf");
  CHECK(leaf.terms[3].definition.weight == 7);

  const compiler::CompiledCost& other = Cost(r.behavior, "other");
  CHECK(TermNames(other) == std::vector<std::string>{"torque", "velocity", "height"});
  CHECK(other.terms[1].definition.weight == 2);  // overrides in middle do not reach a sibling branch

  // Transitions: the class's own first, then its parents', in the order declared.
  REQUIRE(leaf.transitions.size() == 3);
  CHECK(leaf.transitions[0].definition.origin == "leaf");
  CHECK(leaf.transitions[0].definition.measure == ConditionMeasure::kValue);
  CHECK_FALSE(leaf.transitions[0].definition.below);
  CHECK(leaf.transitions[0].definition.threshold == 0.5);
  CHECK(leaf.transitions[1].definition.origin == "middle");
  CHECK(leaf.transitions[1].definition.dwell == 1);
  CHECK(leaf.transitions[2].definition.origin == "root");
  CHECK(leaf.transitions[2].definition.dwell == 5);
  // Transitions are predicted in the horizon unless the spec says `predict: false`.
  CHECK(leaf.transitions[0].definition.predicted);
  CHECK(leaf.transitions[1].definition.predicted);
  CHECK_FALSE(leaf.transitions[2].definition.predicted);
  // Global indices are distinct and dense.
  std::vector<bool> seen(r.behavior.transition_count, false);
  for (const compiler::CompiledCost& c : r.behavior.costs) {
    for (const compiler::CompiledTransition& t : c.transitions) {
      REQUIRE(t.definition.index < r.behavior.transition_count);
      CHECK_FALSE(seen[t.definition.index]);
      seen[t.definition.index] = true;
    }
  }
  CHECK(r.behavior.transition_count == 4);

  // Equal residuals share rows: ctrl, qvel and the height appear in both costs but once in the layout.
  CHECK(r.behavior.residual_dim == 21 + 27 + 1 + 2);
  CHECK(Cost(r.behavior, "other").terms[0].slot == leaf.terms[3].slot);

  // explain names every term with its origin and the classes that changed it.
  const std::string text = compiler::ExplainCostText(r.behavior, 0);
  CHECK(text.find("velocity") != std::string::npos);
  CHECK(text.find("root, changed in middle, changed in leaf") != std::string::npos);
  CHECK(text.find("1. to 'other' when value(time_in_cost) above 0.5") != std::string::npos);
}

TEST_CASE("mirror_of: a class is another's mirror image, names swapped and lateral signs flipped", "[compiler]") {
  compiler::MirrorSpec m;
  m.swaps = {{"left_", "right_"}, {"l_", "r_"}};
  m.negate = {"lateral"};
  CHECK(compiler::MirrorName(m, "left_foot") == "right_foot");
  CHECK(compiler::MirrorName(m, "right_hand_target") == "left_hand_target");
  CHECK(compiler::MirrorName(m, "l_stance") == "r_stance");
  CHECK(compiler::MirrorName(m, "lateral") == "lateral");
  // Components and function names stay; numbers are not names; a negated name is bracketed.
  CHECK(compiler::MirrorExpression(m, "(pos(left_foot) - right_foot_centre + 1e-3 * lateral).xy") ==
        "(pos(right_foot) - left_foot_centre + 1e-3 * (-lateral)).xy");
  CHECK(compiler::MirrorExpression(m, "mocap_pos(left_target) + geom:right_foot") ==
        "mocap_pos(right_target) + geom:left_foot");

  const std::string head =
      "robot: humanoid/humanoid.xml\n"
      "default_cost: l_stand\n"
      "mirror: {swap: [[left_, right_], [l_, r_]], negate: [lateral]}\n"
      "residuals:\n"
      "  lateral: cross([0, 0, 1], heading(torso))\n"
      "classes:\n";
  const std::string l_stand =
      "  l_stand:\n"
      "    terms:\n"
      "      over_foot: {residual: (subtree_com(torso) - pos(left_foot) + 0.1 * lateral).xy, norm: quadratic, weight: 5}\n"
      "      left_arm: {residual: pos(left_hand), norm: quadratic, weight: 1}\n"
      "    transitions:\n"
      "      - {name: left_done, to: r_stand, after: 1}\n";
  const test::CompileResult mirrored = test::CompileSpec(head + l_stand + "  r_stand:\n    mirror_of: l_stand\n");
  const test::CompileResult written = test::CompileSpec(
      head + l_stand +
      "  r_stand:\n"
      "    terms:\n"
      "      over_foot: {residual: (subtree_com(torso) - pos(right_foot) - 0.1 * lateral).xy, norm: quadratic, weight: 5}\n"
      "      right_arm: {residual: pos(right_hand), norm: quadratic, weight: 1}\n"
      "    transitions:\n"
      "      - {name: right_done, to: l_stand, after: 1}\n");
  INFO(mirrored.text() << written.text());
  REQUIRE(mirrored.ok);
  REQUIRE(written.ok);
  const compiler::CompiledCost& a = Cost(mirrored.behavior, "r_stand");
  const compiler::CompiledCost& b = Cost(written.behavior, "r_stand");
  REQUIRE(a.terms.size() == b.terms.size());
  for (size_t i = 0; i < a.terms.size(); i++) {
    CHECK(a.terms[i].definition.name == b.terms[i].definition.name);
    CHECK(a.terms[i].definition.dim == b.terms[i].definition.dim);
  }
  CHECK(mirrored.behavior.slots[a.terms[0].slot].text ==
        "(subtree_com(torso) - pos(right_foot) + 0.1 * (-lateral)).xy");
  REQUIRE(a.transitions.size() == 1);
  CHECK(a.transitions[0].definition.name == "right_done");
  CHECK(mirrored.behavior.costs[a.transitions[0].definition.to_cost].name == "l_stand");
}

TEST_CASE("mirror_of: unknown, a mirror of a mirror, no mirror: and a mirror that declares more are errors",
          "[compiler]") {
  const std::string head = "robot: humanoid/humanoid.xml\ndefault_cost: a\n";
  const std::string a = "  a:\n    terms:\n      t: {residual: pos(left_foot), norm: quadratic, weight: 1}\n";
  const std::string mirror = "mirror: {swap: [[left_, right_]]}\n";
  const std::vector<RefusedSpec> cases = {
      {head + mirror + "classes:\n" + a + "  b:\n    entry: true\n    mirror_of: aa\n",
       "class 'b' mirror_of: unknown class 'aa' (did you mean 'a'?)"},
      {head + mirror + "classes:\n" + a + "  b:\n    entry: true\n    mirror_of: a\n  c:\n    entry: true\n    mirror_of: b\n",
       "class 'c' mirror_of: 'b' is itself a mirror (of 'a')"},
      {head + "classes:\n" + a + "  b:\n    entry: true\n    mirror_of: a\n", "the file has no `mirror:`"},
      {head + mirror + "classes:\n" + a + "  b:\n    entry: true\n    mirror_of: a\n    remove: [t]\n",
       "class 'b': a mirrored class is all mirror"},
      {head + "mirror: {swap: [[left_, left_]]}\nclasses:\n" + a, "mirror swap: expected a pair of two different name prefixes"},
  };
  CheckRefused(cases);
}

TEST_CASE("mixins: an abstract class's terms added after the class's own, overridable below", "[compiler]") {
  const test::CompileResult r = test::CompileSpec(
      "robot: humanoid/humanoid.xml\n"
      "default_cost: a\n"
      "classes:\n"
      "  base:\n"
      "    abstract: true\n"
      "    terms:\n"
      "      effort: {residual: ctrl, norm: quadratic, weight: 1}\n"
      "  planted_root:\n"
      "    abstract: true\n"
      "    terms:\n"
      "      down: {residual: pos(right_foot).z, norm: quadratic, weight: 5}\n"
      "  planted:\n"
      "    extends: planted_root\n"
      "    abstract: true\n"
      "    terms:\n"
      "      still: {residual: linvel(right_foot), norm: quadratic, weight: 6}\n"
      "  a:\n"
      "    extends: base\n"
      "    mixins: [planted]\n"
      "    terms:\n"
      "      own: {residual: pos(torso).z, norm: quadratic, weight: 2}\n"
      "  b:\n"
      "    extends: a\n"
      "    override: {still: {weight: 60}}\n"
      "    transitions:\n"
      "      - {to: a, after: 1}\n");
  INFO(r.text());
  REQUIRE(r.ok);
  const compiler::CompiledCost& a = Cost(r.behavior, "a");
  REQUIRE(a.terms.size() == 4);
  // The parent's, the class's own, then the mixin's (its parent's first), each with the class that declared it.
  CHECK(a.terms[0].definition.name == "effort");
  CHECK(a.terms[1].definition.name == "own");
  CHECK(a.terms[2].definition.name == "down");
  CHECK(a.terms[2].definition.origin == "planted_root");
  CHECK(a.terms[3].definition.name == "still");
  CHECK(a.terms[3].definition.origin == "planted");
  const compiler::CompiledCost& b = Cost(r.behavior, "b");
  REQUIRE(b.terms.size() == 4);
  CHECK(b.terms[3].definition.weight == 60);
  CHECK(b.terms[3].overridden_in == std::vector<std::string>{"b"});
  CHECK(r.behavior.costs.size() == 2);  // mixins are abstract: no costs of their own
}

TEST_CASE("mixins: unknown, a cost, a term twice and a cycle are errors", "[compiler]") {
  const std::string head = "robot: humanoid/humanoid.xml\ndefault_cost: a\nclasses:\n";
  const std::string term = "    terms:\n      t: {residual: ctrl, norm: quadratic, weight: 1}\n";
  const std::vector<RefusedSpec> cases = {
      {head + "  a:\n    mixins: [plantd]\n" + term + "  planted:\n    abstract: true\n" + term.substr(0, 11) +
           "      u: {residual: qvel, norm: quadratic, weight: 1}\n",
       "class 'a' mixes in unknown class 'plantd' (did you mean 'planted'?)"},
      {head + "  a:\n    mixins: [b]\n" + term + "  b:\n" +
           "    terms:\n      u: {residual: qvel, norm: quadratic, weight: 1}\n    transitions:\n      - {to: a, after: 1}\n",
       "class 'a' mixes in 'b', a cost: a mixin is an abstract class"},
      {head + "  a:\n    mixins: [m]\n" + term + "  m:\n    abstract: true\n" + term,
       "class 'a' mixes in 'm', whose term 't' it already has from 'a'"},
      {head + "  a:\n    mixins: [m]\n" + term + "  m:\n    abstract: true\n    mixins: [n]\n" +
           "    terms:\n      u: {residual: qvel, norm: quadratic, weight: 1}\n" + "  n:\n    abstract: true\n    mixins: [m]\n" +
           "    terms:\n      v: {residual: pos(torso), norm: quadratic, weight: 1}\n",
       "class 'm': inheritance cycle m -> n -> m"},
  };
  CheckRefused(cases);
}

TEST_CASE("named transitions: a class below removes one and overrides another in its place", "[compiler]") {
  const test::CompileResult r = test::CompileSpec(
      "robot: humanoid/humanoid.xml\n"
      "default_cost: child\n"
      "classes:\n"
      "  base:\n"
      "    abstract: true\n"
      "    terms:\n"
      "      t: {residual: pos(torso).z, norm: quadratic, weight: 1}\n"
      "    transitions:\n"
      "      - {name: first, to: other, after: 1}\n"
      "      - {name: second, to: other, after: 2}\n"
      "      - {name: third, to: other, after: 3}\n"
      "  child:\n"
      "    extends: base\n"
      "    remove_transitions: [first]\n"
      "    override_transitions:\n"
      "      second: {to: other, when: {residual: pos(torso).z, below: 0.8}, predict: false}\n"
      "    transitions:\n"
      "      - {name: own, to: other, after: 4}\n"
      "  other:\n"
      "    extends: base\n"
      "    remove_transitions: [first, second, third]\n");
  INFO(r.text());
  REQUIRE(r.ok);
  const compiler::CompiledCost& child = Cost(r.behavior, "child");
  REQUIRE(child.transitions.size() == 3);
  // Its own first, then the inherited ones in their order, the overridden one in the place it had.
  CHECK(child.transitions[0].definition.name == "own");
  CHECK(child.transitions[0].definition.origin == "child");
  CHECK(child.transitions[1].definition.name == "second");
  CHECK(child.transitions[1].definition.origin == "base");
  CHECK(child.transitions[1].overridden_in == std::vector<std::string>{"child"});
  CHECK(child.transitions[1].definition.dwell == 0);  // replaced whole: the override has no `after`
  CHECK(child.transitions[1].definition.threshold == 0.8);
  CHECK_FALSE(child.transitions[1].definition.predicted);
  CHECK(child.transitions[2].definition.name == "third");
  CHECK(child.transitions[2].definition.dwell == 3);
  CHECK(Cost(r.behavior, "other").transitions.empty());
  const std::string text = compiler::ExplainCostText(r.behavior, 0);
  INFO(text);
  CHECK(text.find("2. 'second' to 'other' when l2(pos(torso).z) below 0.8, not predicted") != std::string::npos);
  CHECK(text.find("(from base, overridden in child)") != std::string::npos);
}

TEST_CASE("explain: a transition's alterations are shown as one simultaneous set, not a sequence", "[compiler]") {
  const test::CompileResult r = test::CompileSpec(
      "robot: humanoid/humanoid.xml\n"
      "default_cost: a\n"
      "parameters:\n"
      "  x: {value: 1}\n"
      "  y: {value: 2}\n"
      "classes:\n"
      "  a:\n"
      "    terms:\n"
      "      t: {residual: pos(torso).z - x - y, norm: quadratic, weight: 1}\n"
      "    transitions:\n"
      "      - {to: b, after: 1, alter: {x: y, y: x}}\n"
      "  b:\n"
      "    terms:\n"
      "      t: {residual: pos(torso).z - x, norm: quadratic, weight: 1}\n");
  INFO(r.text());
  REQUIRE(r.ok);
  const std::string text = compiler::ExplainCostText(r.behavior, 0);
  INFO(text);
  CHECK(text.find("       sets, all from the state before the switch:\n         x = y\n         y = x\n") !=
        std::string::npos);
  CHECK(text.find("then") == std::string::npos);
}

TEST_CASE("planning: a class's max_substep reaches the costs below it, the nearest class's winning", "[compiler]") {
  const test::CompileResult r = test::CompileSpec(
      "robot: humanoid/humanoid.xml\n"
      "default_cost: fine\n"
      "classes:\n"
      "  root:\n"
      "    abstract: true\n"
      "    planning: {max_substep: 0.02}\n"
      "    terms:\n"
      "      torque: {residual: ctrl, norm: quadratic, weight: 1}\n"
      "  coarse:\n"
      "    extends: root\n"
      "  fine:\n"
      "    extends: root\n"
      "    planning: {max_substep: 0.005}\n"
      "  finer:\n"
      "    extends: fine\n"
      "  free:\n"
      "    terms:\n"
      "      torque: {residual: ctrl, norm: quadratic, weight: 1}\n");
  INFO(r.text());
  REQUIRE(r.ok);
  CHECK(Cost(r.behavior, "coarse").max_substep == 0.02);
  CHECK(Cost(r.behavior, "coarse").max_substep_origin == "root");
  CHECK(Cost(r.behavior, "fine").max_substep == 0.005);
  CHECK(Cost(r.behavior, "finer").max_substep == 0.005);
  CHECK(Cost(r.behavior, "finer").max_substep_origin == "fine");
  CHECK(Cost(r.behavior, "free").max_substep == 0);
  // The generated library carries it; explain says it and where it comes from.
  const std::string source = compiler::GenerateBehaviorSource(r.behavior);
  CHECK(source.find("cost.max_substep = 0.005;  // fine") != std::string::npos);
  int finer = 0;
  while (r.behavior.costs[finer].name != "finer") finer++;
  CHECK(compiler::ExplainCostText(r.behavior, finer).find("substeps of at most 0.005 s  (from fine)") !=
        std::string::npos);
  CHECK(compiler::ExplainCostJson(r.behavior, finer).find("\"max_substep_s\":0.005,\"max_substep_origin\":\"fine\"") != std::string::npos);
}

TEST_CASE("expressions have the dimensions the compiler computes", "[compiler]") {
  struct Case {
    const char* expression;
    int dim;
  };
  const std::vector<Case> cases = {
      {"ctrl", 21}, {"qpos", 28}, {"qvel", 27}, {"qvel[6:]", 21}, {"qpos[0:3]", 3}, {"qvel[2]", 1},
      {"pos(torso)", 3}, {"pos(torso).xy", 2}, {"pos(torso).zyx", 3}, {"mat(torso)", 9}, {"axis_z(pelvis)", 3},
      {"heading(torso)", 3}, {"linvel(head)", 3}, {"angacc(head)", 3}, {"com", 3}, {"subtree_linvel(torso)", 3},
      {"qpos(root)", 7}, {"qvel(root)", 6}, {"qpos(right_knee)", 1}, {"ctrl(abdomen_y)", 1}, {"time", 1},
      {"time_in_cost", 1}, {"gravity", 3}, {"dot(pos(torso), pos(head))", 1}, {"cross(pos(torso), pos(head))", 3},
      {"norm(qvel)", 1}, {"normalize(pos(head).xy)", 2}, {"[pos(torso), qvel[0], 1]", 5},
      {"mat(torso) * pos(head)", 3}, {"transpose(mat(torso)) * mat(head)", 9}, {"2 * pos(torso) - 1", 3},
      {"pos(torso) / [1, 2, 4]", 3}, {"segment_offset_xy(com, pos(left_foot), pos(right_foot))", 2},
      {"segment_offset(com, pos(left_foot), pos(right_foot))", 3}, {"clamp(qvel, -1, 1)", 27},
      {"atan2(pos(torso).y, pos(torso).x)", 1}, {"pos(geom:torso)", 3}, {"-abs(sin(qpos[7:10]))", 3},
  };
  for (const Case& c : cases) {
    const std::string yaml = std::string("robot: humanoid/humanoid.xml\ndefault_cost: c\nclasses:\n  c:\n    terms:\n") +
                             "      t: {residual: \"" + c.expression + "\", norm: quadratic, weight: 1}\n";
    const test::CompileResult r = test::CompileSpec(yaml);
    INFO(c.expression << "\n" << r.text());
    REQUIRE(r.ok);
    CHECK(r.behavior.costs[0].terms[0].definition.dim == c.dim);
  }
}

TEST_CASE("generated code is deterministic and keyed by a content hash", "[compiler]") {
  const test::CompileResult a = test::CompileSpec(kHierarchy);
  const test::CompileResult b = test::CompileSpec(kHierarchy);
  REQUIRE(a.ok);
  REQUIRE(b.ok);
  CHECK(a.behavior.content_hash.size() == 16);
  CHECK(a.behavior.content_hash == b.behavior.content_hash);
  CHECK(compiler::GenerateBehaviorSource(a.behavior) == compiler::GenerateBehaviorSource(b.behavior));
  // Any change of the spec, even a comment, changes the hash.
  const test::CompileResult c = test::CompileSpec(std::string(kHierarchy) + "# a comment\n");
  REQUIRE(c.ok);
  CHECK(c.behavior.content_hash != a.behavior.content_hash);
  CHECK(compiler::GenerateBehaviorSource(c.behavior).find(c.behavior.content_hash) != std::string::npos);
}

}  // namespace hmpc
