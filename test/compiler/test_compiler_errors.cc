// One failing spec per error class: the message, and the line and column it points at.
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "test/fixtures/compiler_fixtures.h"

namespace hmpc {
namespace {

using compiler::Severity;

// A valid spec whose lines the cases below replace; line numbers in the cases count from 1 here.
const char* const kHeader =
    "robot: humanoid/humanoid.xml\n"  // 1
    "default_cost: stand\n";          // 2

// `token` is what the error must point at: its first occurrence on line `line` gives the expected column.
struct ErrorCase {
  const char* what;
  std::string yaml;
  int line;
  std::string token;
  const char* message;
};

std::vector<ErrorCase> Cases() {
  const std::string h = kHeader;
  const std::string stand_class =
      "classes:\n"                                                                   // 3
      "  stand:\n"                                                                   // 4
      "    terms:\n";                                                                // 5
  const std::string ok_term = "      height: {residual: pos(torso).z - 1.2, norm: quadratic, weight: 1}\n";  // 6
  return {
      {"invalid YAML", h + "classes: [a, b\n", 4, "", "invalid YAML"},
      {"unknown top-level key", h + "clases: {}\n", 3, "clases", "unknown key 'clases' (did you mean 'classes'?)"},
      {"missing required key", "default_cost: stand\nclasses: {}\n", 1, "default_cost", "missing required key 'robot'"},
      {"unknown norm", h + stand_class + "      height: {residual: pos(torso).z, norm: quadratc, weight: 1}\n", 6, "quadratc",
       "unknown norm 'quadratc' (did you mean 'quadratic'?)"},
      {"norm without its parameter", h + stand_class + "      height: {residual: pos(torso).z, norm: smooth_abs, weight: 1}\n", 6, "smooth_abs", "write {type: smooth_abs, a: ...}"},
      {"norm parameter missing", h + stand_class + "      height: {residual: pos(torso).z, norm: {type: power}, weight: 1}\n", 6, "{type", "missing required key 'p'"},
      {"bad norm parameter", h + stand_class + "      height: {residual: pos(torso).z, norm: {type: smooth_abs, a: -1}, weight: 1}\n", 6, "{type", "needs a > 0"},
      {"unknown norm key", h + stand_class + "      height: {residual: pos(torso).z, norm: {type: smooth_abs, a: 1, b: 2}, weight: 1}\n", 6, "b: 2", "unknown key 'b'"},
      {"wrong type", h + stand_class + "      height: {residual: pos(torso).z, norm: quadratic, weight: heavy}\n", 6, "heavy",
       "expected a finite number, found 'heavy'"},
      {"weight out of range", h + stand_class + "      height: {residual: pos(torso).z, norm: quadratic, weight: {value: 5, max: 2}}\n", 6, "{value", "outside its range [0, 2]"},
      {"negative weight", h + stand_class + "      height: {residual: pos(torso).z, norm: quadratic, weight: -1}\n", 6, "-1",
       "outside its range"},
      {"missing term field", h + stand_class + "      height: {residual: pos(torso).z, weight: 1}\n", 6, "{residual",
       "term 'height': missing required key 'norm'"},
      {"unknown term key", h + stand_class + "      height: {residual: ctrl, norm: quadratic, weight: 1, wieght: 2}\n", 6, "wieght",
       "unknown key 'wieght'"},
      {"unknown body", h + stand_class + "      height: {residual: pos(torsoo).z, norm: quadratic, weight: 1}\n", 6, "torsoo",
       "no body or site named 'torsoo' (did you mean 'torso'?)"},
      {"expression syntax", h + stand_class + "      height: {residual: \"pos(torso).z -\", norm: quadratic, weight: 1}\n", 6, "\", norm",
       "syntax error: expected a value, found the end"},
      {"shape mismatch", h + stand_class + "      height: {residual: pos(torso) - pos(head).xy, norm: quadratic, weight: 1}\n", 6, "- pos(head)", "cannot subtract a 3-vector and a 2-vector"},
      {"division by a constant zero", h + stand_class + "      height: {residual: pos(torso).z / 0, norm: quadratic, weight: 1}\n", 6, "0,",
       "division by the constant 0: the residual would be inf or NaN at every state"},
      {"sqrt of a negative constant", h + stand_class + "      height: {residual: sqrt(-2) * pos(torso).z, norm: quadratic, weight: 1}\n", 6, "-2",
       "sqrt of the negative constant -2.000000: the residual would be NaN at every state"},
      {"constant overflow", h + stand_class + "      height: {residual: pos(torso).z + 1e308 * 10, norm: quadratic, weight: 1}\n", 6, "* 10",
       "this constant expression is not finite (inf)"},
      {"unknown function", h + stand_class + "      height: {residual: posit(torso), norm: quadratic, weight: 1}\n", 6, "posit",
       "unknown function 'posit'; valid: pos, mat"},
      {"unknown name", h + stand_class + "      height: {residual: pos(torso).z - hieght, norm: quadratic, weight: 1}\n", 6, "hieght",
       "unknown name 'hieght'"},
      {"component out of range", h + stand_class + "      height: {residual: pos(torso).w, norm: quadratic, weight: 1}\n", 6, ".w",
       "selects component w of a 3-vector"},
      {"slice out of range", h + stand_class + "      height: {residual: \"qvel[20:40]\", norm: quadratic, weight: 1}\n", 6, "[20",
       "outside a 27-vector"},
      {"wrong object type", h + stand_class + "      height: {residual: qpos(torso), norm: quadratic, weight: 1}\n", 6, "torso)",
       "the model has no joint named 'torso'"},
      {"unknown joint", h + stand_class + "      height: {residual: qvel(right_kne), norm: quadratic, weight: 1}\n", 6, "right_kne",
       "did you mean 'right_knee'?"},
      {"unknown parent", h + "classes:\n  base: {abstract: true}\n  stand:\n    extends: bse\n    terms:\n" + ok_term, 6, "bse",
       "extends unknown class 'bse' (did you mean 'base'?)"},
      {"inheritance cycle", h + "classes:\n  a: {extends: b, abstract: true}\n  b: {extends: a, abstract: true}\n  stand:\n    terms:\n" +
       ok_term, 4, "b,", "inheritance cycle a -> b -> a"},
      {"override of a term not inherited", h + "classes:\n  base:\n    abstract: true\n    terms:\n" + ok_term +
       "  stand:\n    extends: base\n    override:\n      heigth: {weight: 2}\n", 11, "heigth",
       "overrides term 'heigth', which it does not inherit (did you mean 'height'?)"},
      {"removal of a term not inherited", h + "classes:\n  base:\n    abstract: true\n    terms:\n" + ok_term +
       "  stand:\n    extends: base\n    remove: [hieght]\n    terms:\n      other: {residual: ctrl, norm: quadratic, weight: 1}\n", 10, "hieght", "removes term 'hieght', which it does not inherit (did you mean 'height'?)"},
      {"term added twice", h + "classes:\n  base:\n    abstract: true\n    terms:\n" + ok_term +
       "  stand:\n    extends: base\n    terms:\n" + ok_term, 11, "height", "already inherits from 'base'"},
      {"transition to an unknown cost", h + stand_class + ok_term + "    transitions:\n      - {to: wlak, after: 1}\n", 8, "wlak",
       "unknown cost 'wlak'"},
      {"transition to an abstract class", h + "classes:\n  base: {abstract: true}\n  stand:\n    extends: base\n    terms:\n" +
       ok_term + "    transitions:\n      - {to: base, after: 1}\n", 10, "base", "class 'base' is abstract"},
      {"predict that is not a boolean", h + stand_class + ok_term +
       "    transitions:\n      - {to: stand, after: 1, predict: sometimes}\n", 8, "sometimes",
       "predict: expected true or false, found the scalar 'sometimes'"},
      {"enabled_by an unknown term", h + stand_class + ok_term +
       "    transitions:\n      - {to: stand, after: 1, enabled_by: hieght}\n", 8, "hieght",
       "enabled_by: 'hieght' is not a term of cost 'stand' (did you mean 'height'?)"},
      {"enabled_by a term an inheriting cost lacks", h + "classes:\n  base:\n    abstract: true\n    transitions:\n"
       "      - {to: stand, after: 1, enabled_by: height}\n  stand:\n    extends: base\n    terms:\n" + ok_term +
       "  other:\n    extends: base\n    entry: true\n    terms:\n      effort: {residual: ctrl, norm: quadratic, weight: 1}\n",
       7, "height", "enabled_by: 'height' is not a term of cost 'other'"},
      {"planning substep out of range", h + stand_class + ok_term + "    planning: {max_substep: 0.5}\n", 7, "0.5",
       "class 'stand' planning max_substep: expected seconds in (0, 0.1], found 0.5"},
      {"planning without its substep", h + stand_class + ok_term + "    planning: {}\n", 7, "{}",
       "missing required key 'max_substep'"},
      {"unknown planning key", h + stand_class + ok_term + "    planning: {max_substep: 0.01, sweeps: 3}\n", 7, "sweeps",
       "unknown key 'sweeps'"},
      {"transition without condition", h + stand_class + ok_term + "    transitions:\n      - {to: stand}\n", 8, "{to",
       "needs 'when' (a condition), 'after' (seconds in the cost), or both"},
      {"threshold given twice", h + stand_class + ok_term +
       "    transitions:\n      - to: stand\n        when: {residual: time_in_cost, below: 1, above: 2}\n", 9, "{residual",
       "give exactly one of 'below' and 'above'"},
      {"value of a vector condition", h + stand_class + ok_term +
       "    transitions:\n      - to: stand\n        when: {residual: pos(torso), norm: value, below: 1}\n", 9, "value",
       "norm 'value' takes a scalar condition, found a 3-vector"},
      {"unknown condition norm", h + stand_class + ok_term +
       "    transitions:\n      - to: stand\n        when: {residual: pos(torso), norm: l1, below: 1}\n", 9, "l1",
       "unknown condition norm 'l1'"},
      {"alteration of an unknown parameter", h + "parameters: {target: [1, 0, 0]}\n" + stand_class + ok_term +
       "    transitions:\n      - to: stand\n        after: 1\n        alter: {targt: pos(torso)}\n", 11, "targt",
       "alteration target 'targt' is not a parameter (did you mean 'target'?)"},
      {"alteration of the wrong size", h + "parameters: {target: [1, 0, 0]}\n" + stand_class + ok_term +
       "    transitions:\n      - to: stand\n        after: 1\n        alter: {target: pos(torso).xy}\n", 11, "pos(torso).xy",
       "target has 3 values, the expression is a 2-vector"},
      {"alteration of a body that is not mocap", h + stand_class + ok_term +
       "    transitions:\n      - to: stand\n        after: 1\n        alter: {\"mocap_pos(head)\": pos(torso)}\n", 10, "head)",
       "'head' is not a mocap body of the model (the model has none)"},
      {"unknown default cost", "robot: humanoid/humanoid.xml\ndefault_cost: stnd\n" + stand_class + ok_term, 2, "stnd",
       "unknown cost 'stnd' (did you mean 'stand'?)"},
      {"reserved parameter name", h + "parameters: {qpos: 1}\n" + stand_class + ok_term, 3, "qpos",
       "'qpos' is a built-in name"},
      {"parameter outside its range", h + "parameters: {height: {value: 2, max: 1.5}}\n" + stand_class + ok_term, 3, "height",
       "value 2 is above max 1.5"},
      {"position with two values", h + "parameters: {goal: {value: [1, 2], type: position}}\n" + stand_class + ok_term, 3, "goal",
       "a position has three values"},
      {"residual cycle", h + "residuals:\n  a: b + 1\n  b: a * 2\n" + stand_class + ok_term, 5, "a * 2",
       "refers to itself"},
      {"duplicate key", h + stand_class + ok_term + ok_term, 7, "height", "'height' is defined twice"},
      {"missing robot model", "robot: nowhere/robot.xml\ndefault_cost: stand\n" + stand_class + ok_term, 1, "nowhere",
       "not found"},
      {"class without terms", h + "classes:\n  stand: {}\n", 4, "stand", "cost 'stand' has no terms"},
      {"term that is not a mapping", h + stand_class + "      height: 3\n", 6, "3", "expected a mapping, found the scalar '3'"},
      {"invalid name", h + stand_class + "      2height: {residual: ctrl, norm: quadratic, weight: 1}\n", 6, "2height",
       "'2height' is not a valid name"},
      // Named transitions, as terms: removed, overridden, added; and the trap they fix, an inherited transition
      // to a class that is now the cost itself.
      {"inherited transition to the cost itself",
       h + "classes:\n  base:\n    abstract: true\n    terms:\n" + ok_term +
           "    transitions:\n      - {name: down, to: stand, after: 1}\n  stand:\n    extends: base\n", 9, "stand,",
       "cost 'stand': transition 'down' of class 'base' goes to 'stand' itself, so it would re-enter the cost each "
       "time it fires; remove_transitions it in 'stand', or mark it restart: true if re-entering is meant"},
      {"own transition to the cost itself", h + stand_class + ok_term + "    transitions:\n      - {to: stand, after: 1}\n", 8,
       "stand,", "a transition of class 'stand' goes to 'stand' itself"},
      {"removing a transition not inherited",
       h + "classes:\n  base:\n    abstract: true\n    terms:\n" + ok_term +
           "    transitions:\n      - {name: down, to: crouch, after: 1}\n  stand:\n    extends: base\n"
           "    remove_transitions: [dwn]\n  crouch:\n    extends: base\n    remove_transitions: [down]\n",
       12, "dwn", "class 'stand' removes transition 'dwn', which it does not inherit (did you mean 'down'?)"},
      {"overriding a transition not inherited",
       h + stand_class + ok_term + "    override_transitions:\n      down: {to: stand, restart: true, after: 1}\n", 8, "down",
       "class 'stand' overrides transition 'down', which it does not inherit"},
      {"adding a transition inherited",
       h + "classes:\n  base:\n    abstract: true\n    terms:\n" + ok_term +
           "    transitions:\n      - {name: down, to: crouch, after: 1}\n  stand:\n    extends: base\n"
           "    transitions:\n      - {name: down, to: crouch, after: 2}\n  crouch:\n    extends: base\n"
           "    remove_transitions: [down]\n",
       13, "down", "class 'stand' adds transition 'down', which it already inherits from 'base'; change it under "
                   "'override_transitions', or 'remove_transitions' it first"},
      {"two transitions of a class named alike",
       h + stand_class + ok_term + "    transitions:\n      - {name: t, to: stand, restart: true, after: 1}\n"
           "      - {name: t, to: stand, restart: true, after: 2}\n", 9, "t,", "two transitions are named 't'"},
      {"tab in the indentation", h + stand_class + "\theight: {residual: ctrl, norm: quadratic, weight: 1}\n", 6, "\t",
       "invalid YAML: a tab in the indentation (YAML forbids tabs there: indent with spaces)"},
      {"unquoted expression that starts with '['",
       h + stand_class + "      up: {residual: [axis_z(torso) - [0, 0, 1]], norm: quadratic, weight: 1}\n", 6, "[0, 0",
       "(an expression is a string: quote one that starts with '['"},
      {"a sequence where an expression is expected",
       h + stand_class + "      up:\n        residual: [pos(torso).z, pos(head).z]\n        norm: quadratic\n        weight: 1\n", 7,
       "[pos", "found a sequence (quote an expression that starts with '[': \"[a, b]\")"},
      {"a joint where a body is expected", h + stand_class + "      up: {residual: pos(right_knee).z, norm: quadratic, weight: 1}\n",
       6, "right_knee", "no body or site named 'right_knee' ('right_knee' is a joint: use qpos(right_knee) or qvel(right_knee))"},
      {"a body where a joint is expected", h + stand_class + "      up: {residual: qpos(torso), norm: quadratic, weight: 1}\n",
       6, "torso", "('torso' is a body: use pos(torso), linvel(torso), mat(torso), ...)"},
  };
}

}  // namespace

TEST_CASE("every error class has a message that points at its line and column", "[compiler][errors]") {
  for (const ErrorCase& c : Cases()) {
    const test::CompileResult result = test::CompileSpec(c.yaml);
    INFO("case: " << c.what << "\n" << c.yaml << "\ndiagnostics:\n" << result.text());
    CHECK_FALSE(result.ok);
    const int column = c.token.empty() ? 0 : test::ColumnOf(c.yaml, c.line, c.token);
    REQUIRE(column != -1);
    CHECK(test::HasDiagnostic(result, Severity::kError, c.line, column, c.message));
  }
}

TEST_CASE("malformed files get an error, never a crash", "[compiler][errors]") {
  struct Malformed {
    const char* what;
    std::string text;
    const char* message;
  };
  std::string deep = "classes: ";
  for (int i = 0; i < 5000; i++) deep += "[";
  std::string huge = std::string(kHeader) + "# " + std::string(5 << 20, 'x') + "\n";
  std::string binary = "robot: \x01\x02\x00\xff\xfe garbage";
  binary.resize(40, '\0');
  const std::vector<Malformed> cases = {
      {"empty file", "", "empty file"},
      {"only a comment", "# nothing here\n", "empty file"},
      {"a scalar", "42\n", "expected a mapping with 'robot'"},
      {"a list", "- a\n- b\n", "expected a mapping with 'robot'"},
      {"binary garbage", binary, "not a text file"},
      {"invalid UTF-8", std::string(kHeader) + "description: \xc3\x28\n", "not valid UTF-8"},
      {"deeply nested", deep, "invalid YAML"},
      {"many megabytes", huge, "limited to"},
      {"tabs for indentation", std::string(kHeader) + "classes:\n\tstand: {}\n", "invalid YAML"},
  };
  for (const Malformed& c : cases) {
    const test::CompileResult result = test::CompileSpec(c.text);
    INFO("case: " << c.what << "\ndiagnostics:\n" << result.text());
    CHECK_FALSE(result.ok);
    CHECK(result.text().find(c.message) != std::string::npos);
    CHECK(result.text().find("spec.yaml") == 0);
  }
}

TEST_CASE("all errors of a file are reported in one run", "[compiler][errors]") {
  const test::CompileResult result = test::CompileSpec(
      "robot: humanoid/humanoid.xml\n"
      "default_cost: stand\n"
      "clases: {}\n"
      "classes:\n"
      "  stand:\n"
      "    terms:\n"
      "      a: {residual: pos(torsoo), norm: quadratic, weight: 1}\n"
      "      b: {residual: ctrl, norm: quadratc, weight: 1}\n"
      "      c: {residual: qvel, norm: quadratic, weight: -2}\n");
  INFO(result.text());
  CHECK(result.diagnostics.error_count() == 4);
  CHECK(test::HasDiagnostic(result, Severity::kError, 3, 1, "unknown key 'clases'"));
  CHECK(test::HasDiagnostic(result, Severity::kError, 7, 25, "torsoo"));
  CHECK(test::HasDiagnostic(result, Severity::kError, 8, 33, "quadratc"));
  CHECK(test::HasDiagnostic(result, Severity::kError, 9, 52, "weight"));
  // Sorted by line, each as file:line:col: error: message.
  CHECK(result.text().rfind("spec.yaml:3:1: error: behavior file: unknown key 'clases'", 0) == 0);
}

TEST_CASE("a broken extends is reported once, at its root: nothing that only follows from it", "[compiler][errors]") {
  const test::CompileResult result = test::CompileSpec(
      "robot: humanoid/humanoid.xml\n"                                              // 1
      "default_cost: stand\n"                                                       // 2
      "residuals:\n"                                                                // 3
      "  height: pos(torso).z\n"                                                    // 4
      "classes:\n"                                                                  // 5
      "  standing:\n"                                                               // 6
      "    abstract: true\n"                                                        // 7
      "    extends: commn\n"                                                        // 8
      "    terms:\n"                                                                // 9
      "      h: {residual: height - 1.2, norm: quadratic, weight: 1}\n"             // 10
      "  stand:\n"                                                                  // 11
      "    extends: standing\n"                                                     // 12
      "    terms:\n"                                                                // 13
      "      x: {residual: pos(torsoo).z, norm: quadratic, weight: 1}\n"            // 14
      "    transitions:\n"                                                          // 15
      "      - {to: crouch, after: 1}\n"                                            // 16
      "  crouch:\n"                                                                 // 17
      "    terms:\n"                                                                // 18
      "      c: {residual: pos(torso).z - 0.8, norm: quadratic, weight: 1}\n"       // 19
      "    transitions:\n"                                                          // 20
      "      - {to: stand, after: 1}\n");                                           // 21
  INFO(result.text());
  // The root cause, and the broken classes' own mistakes; not "default_cost: unknown cost 'stand'", not the
  // transition to 'stand', not residual 'height' unused, not 'crouch' unreached.
  CHECK(test::HasDiagnostic(result, Severity::kError, 8, 14, "class 'standing' extends unknown class 'commn'"));
  CHECK(test::HasDiagnostic(result, Severity::kError, 14, 25, "no body or site named 'torsoo'"));
  CHECK(result.diagnostics.error_count() == 2);
  CHECK(result.diagnostics.warning_count() == 0);
  CHECK(result.text().find("unknown cost") == std::string::npos);
}

TEST_CASE("warnings: unreachable costs, terms at weight zero everywhere, unused residuals", "[compiler][errors]") {
  const test::CompileResult result = test::CompileSpec(
      "robot: humanoid/humanoid.xml\n"
      "default_cost: stand\n"
      "residuals:\n"
      "  unused: pos(head)\n"
      "classes:\n"
      "  stand:\n"
      "    terms:\n"
      "      a: {residual: ctrl, norm: quadratic, weight: 1}\n"
      "      b: {residual: qvel, norm: quadratic, weight: 0}\n"
      "      c: {residual: pos(torso), norm: quadratic, weight: 0, dormant: true}\n"
      "  island:\n"
      "    terms:\n"
      "      d: {residual: ctrl, norm: quadratic, weight: 1}\n"
      "  start_here:\n"
      "    entry: true\n"
      "    terms:\n"
      "      e: {residual: ctrl, norm: quadratic, weight: 1}\n");
  INFO(result.text());
  CHECK(result.ok);
  CHECK(result.diagnostics.error_count() == 0);
  CHECK(result.diagnostics.all().size() == 3);
  CHECK(test::HasDiagnostic(result, Severity::kWarning, 4, 3, "residual 'unused' is not used"));
  CHECK(test::HasDiagnostic(result, Severity::kWarning, 9, 7, "term 'b' has weight 0 in every cost"));
  CHECK(test::HasDiagnostic(result, Severity::kWarning, 11, 3, "cost 'island' is not the default cost, no transition reaches it"));
}

TEST_CASE("past 50 errors they are counted, not shown, and the checks that follow are skipped", "[compiler][errors]") {
  // 60 unknown top-level keys and a term with an unknown body: the reader's 60 errors pass the limit, so the
  // body (an error of the later check) is never looked at.
  std::string yaml =
      "robot: humanoid/humanoid.xml\n"
      "default_cost: stand\n"
      "classes:\n"
      "  stand:\n"
      "    terms:\n"
      "      a: {residual: pos(torsoo), norm: quadratic, weight: 1}\n";
  for (int i = 0; i < 60; i++) yaml += "junk_" + std::to_string(i) + ": 1\n";
  const test::CompileResult result = test::CompileSpec(yaml);
  CHECK_FALSE(result.ok);
  CHECK(result.diagnostics.error_count() == 60);
  CHECK(result.diagnostics.Stopped());
  CHECK(result.diagnostics.all().size() == compiler::Diagnostics::kShownLimit);
  CHECK(test::HasDiagnostic(result, Severity::kError, 7, 1, "unknown key 'junk_0'"));
  CHECK(test::HasDiagnostic(result, Severity::kError, 56, 1, "unknown key 'junk_49'"));
  CHECK_FALSE(test::HasDiagnostic(result, Severity::kError, 57, 1, "unknown key 'junk_50'"));
  CHECK(result.text().find("torsoo") == std::string::npos);
  CHECK(result.text().find("error: too many errors: 60 in all, the first 50 shown") != std::string::npos);
}

TEST_CASE("the same diagnostic reported twice is kept once, at another place or with another message it is another", "[compiler][errors]") {
  compiler::Diagnostics d;
  d.Error({"a.yaml", 3, 4}, "bad");
  d.Error({"a.yaml", 3, 4}, "bad");
  d.Warning({"a.yaml", 3, 4}, "bad");
  d.Error({"a.yaml", 3, 5}, "bad");
  d.Error({"b.yaml", 3, 4}, "bad");
  d.Error({"a.yaml", 3, 4}, "worse");
  CHECK(d.error_count() == 4);
  CHECK(d.warning_count() == 1);
  CHECK(d.all().size() == 5);
  CHECK_FALSE(d.Stopped());
  for (int i = 0; i < 60; i++) d.Warning({"a.yaml", 10 + i, 1}, "unused");
  CHECK(d.warning_count() == 61);
  CHECK(d.FormatText().find("warning: 11 more warnings not shown") != std::string::npos);
  CHECK_FALSE(d.Stopped());  // warnings never stop the check
}

}  // namespace hmpc
