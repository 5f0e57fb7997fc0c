// `imports:`: classes, residuals and parameters of another file, extended as if written here; its errors at its
// own lines; cycles, missing files, another robot and names defined twice refused at the import.
#include <stdlib.h>

#include <fstream>
#include <string>

#include <catch2/catch.hpp>

#include "compiler/behavior_compiler.h"
#include "compiler/explain.h"

namespace hmpc {
namespace {

using compiler::Severity;

class Folder {
 public:
  Folder() {
    char pattern[] = "/tmp/hmpc-imports-XXXXXX";
    path_ = mkdtemp(pattern);
  }
  ~Folder() { std::system(("rm -rf '" + path_ + "'").c_str()); }
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string path = path_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  }

 private:
  std::string path_;
};

struct Compiled {
  bool ok = false;
  compiler::Diagnostics diagnostics;
  compiler::CompiledBehavior behavior;
};

int CostIndex(const compiler::CompiledBehavior& b, const std::string& name) {
  for (size_t i = 0; i < b.costs.size(); i++) {
    if (b.costs[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

Compiled Compile(const std::string& path) {
  Compiled c;
  c.ok = compiler::CompileBehaviorFile(path, &c.diagnostics, &c.behavior);
  return c;
}

bool Has(const Compiled& c, const std::string& file, int line, const std::string& substring) {
  for (const compiler::Diagnostic& d : c.diagnostics.all()) {
    if (d.location.file == file && d.location.line == line && d.message.find(substring) != std::string::npos) {
      return true;
    }
  }
  return false;
}

const char* const kBase =
    "robot: humanoid/humanoid.xml\n"                                                    // 1
    "default_cost: upright\n"                                                           // 2
    "parameters:\n"                                                                     // 3
    "  height: {value: 1.25}\n"                                                         // 4
    "residuals:\n"                                                                      // 5
    "  torso_z: pos(torso).z\n"                                                         // 6
    "classes:\n"                                                                        // 7
    "  standing:\n"                                                                     // 8
    "    abstract: true\n"                                                              // 9
    "    terms:\n"                                                                      // 10
    "      effort: {residual: ctrl, norm: quadratic, weight: 0.1}\n"                    // 11
    "      tall: {residual: torso_z - height, norm: quadratic, weight: 100}\n"          // 12
    "  upright:\n"                                                                      // 13
    "    extends: standing\n";                                                          // 14

const char* const kCrouch =
    "robot: humanoid/humanoid.xml\n"                                                    // 1
    "default_cost: crouch\n"                                                            // 2
    "imports: [base.yaml]\n"                                                            // 3
    "classes:\n"                                                                        // 4
    "  crouch:\n"                                                                       // 5
    "    extends: standing\n"                                                           // 6
    "    override: {tall: {weight: 300}}\n";                                            // 7

TEST_CASE("imports: a class of another file is extended as if written here, and the hash covers that file",
          "[compiler][imports]") {
  Folder folder;
  folder.Write("base.yaml", kBase);
  const std::string crouch = folder.Write("crouch.yaml", kCrouch);
  const Compiled a = Compile(crouch);
  INFO(a.diagnostics.FormatText());
  REQUIRE(a.ok);
  CHECK(a.diagnostics.warning_count() == 0);  // base.yaml's cost 'upright', unreached here, is base.yaml's
  REQUIRE(CostIndex(a.behavior, "crouch") >= 0);
  const compiler::CompiledCost& cost = a.behavior.costs[CostIndex(a.behavior, "crouch")];
  REQUIRE(cost.terms.size() == 2);
  CHECK(cost.terms[1].definition.name == "tall");
  CHECK(cost.terms[1].definition.origin == "standing");
  CHECK(cost.terms[1].definition.weight == 300);
  CHECK(a.behavior.parameter_dim == 1);  // base.yaml's parameter, used through its residual
  CHECK(compiler::ExplainCostText(a.behavior, CostIndex(a.behavior, "crouch")).find("torso_z - height") !=
        std::string::npos);
  // The same importing file over a changed base is another behavior.
  folder.Write("base.yaml", std::string(kBase).replace(std::string(kBase).find("1.25"), 4, "1.20"));
  const Compiled b = Compile(crouch);
  REQUIRE(b.ok);
  CHECK(b.behavior.content_hash != a.behavior.content_hash);
}

TEST_CASE("imports: an error in the imported file points at its own line", "[compiler][imports]") {
  Folder folder;
  const std::string base = folder.Write("base.yaml", std::string(kBase).replace(std::string(kBase).find("ctrl"), 4, "ctrll"));
  const Compiled c = Compile(folder.Write("crouch.yaml", kCrouch));
  INFO(c.diagnostics.FormatText());
  CHECK_FALSE(c.ok);
  CHECK(Has(c, base, 11, "unknown name 'ctrll' (did you mean 'ctrl'?)"));
}

TEST_CASE("imports: a missing file, a cycle, another robot and a name in two files are refused", "[compiler][imports]") {
  Folder folder;
  SECTION("missing") {
    const std::string crouch = folder.Write("crouch.yaml", kCrouch);
    const Compiled c = Compile(crouch);
    INFO(c.diagnostics.FormatText());
    CHECK(Has(c, crouch, 3, "imports: cannot open 'base.yaml'"));
  }
  SECTION("cycle") {
    const std::string a = folder.Write("a.yaml", std::string(kCrouch).replace(std::string(kCrouch).find("base"), 4, "b"));
    const std::string b = folder.Write("b.yaml", std::string(kBase).insert(std::string(kBase).find("parameters"), "imports: [a.yaml]\n"));
    const Compiled c = Compile(a);
    INFO(c.diagnostics.FormatText());
    CHECK_FALSE(c.ok);
    CHECK(Has(c, b, 3, "imports form a cycle: "));
  }
  SECTION("another robot") {
    std::string other = kBase;
    other.replace(0, std::string("robot: humanoid/humanoid.xml").size(), "robot: arm/arm.xml");
    folder.Write("base.yaml", other);
    const std::string crouch = folder.Write("crouch.yaml", kCrouch);
    const Compiled c = Compile(crouch);
    INFO(c.diagnostics.FormatText());
    CHECK(Has(c, crouch, 3, "imports: 'base.yaml' is for robot 'arm/arm.xml', this file for 'humanoid/humanoid.xml'"));
  }
  SECTION("a class in two files") {
    const std::string base = folder.Write("base.yaml", kBase);
    const std::string crouch = folder.Write("crouch.yaml", std::string(kCrouch) + "  upright:\n    extends: standing\n");
    const Compiled c = Compile(crouch);
    INFO(c.diagnostics.FormatText());
    CHECK_FALSE(c.ok);
    CHECK(Has(c, crouch, 8, "class 'upright' is also defined at " + base + ":13:3"));
    CHECK(Has(c, base, 13, "class 'upright' is also defined at " + crouch + ":8:3"));
  }
  SECTION("a file imported twice, through two others, is one") {
    folder.Write("base.yaml", kBase);
    folder.Write("left.yaml", "robot: humanoid/humanoid.xml\ndefault_cost: l\nimports: [base.yaml]\nclasses:\n"
                              "  l: {extends: standing}\n");
    folder.Write("right.yaml", "robot: humanoid/humanoid.xml\ndefault_cost: r\nimports: [base.yaml]\nclasses:\n"
                               "  r: {extends: standing}\n");
    const Compiled c = Compile(folder.Write("both.yaml", "robot: humanoid/humanoid.xml\ndefault_cost: l\n"
                                                         "imports: [left.yaml, right.yaml]\nclasses: {}\n"));
    INFO(c.diagnostics.FormatText());
    CHECK(c.ok);
    CHECK(c.behavior.costs.size() == 3);  // l, upright (once), r
  }
}

}  // namespace
}  // namespace hmpc
