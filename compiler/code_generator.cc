#include "compiler/code_generator.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "compiler/model_catalog.h"
#include "compiler/version.h"
#include "runtime/util/json_writer.h"

namespace hmpc {
namespace compiler {
namespace {

// A C++ double literal that reads back as exactly `v`.
std::string Number(double v) {
  if (std::isinf(v)) return v > 0 ? "HUGE_VAL" : "-HUGE_VAL";
  std::string s = JsonNumber(v);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c == '\n') {
      out += "\\n";
    } else if (c < 0x20 || c >= 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\%03o", c);
      out += escaped;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

// For comments: one line, no comment terminators.
std::string OneLine(const std::string& s) {
  std::string out;
  for (char c : s) out += (c == '\n' || c == '\r') ? ' ' : c;
  size_t p;
  while ((p = out.find("*/")) != std::string::npos) out.replace(p, 2, "* /");
  while (!out.empty() && out.back() == '\\') out.pop_back();
  return out;
}

std::string Int(int v) { return std::to_string(v); }

std::string CamelCase(const std::string& s) {
  std::string out;
  bool upper = true;
  for (char c : s) {
    if (c == '_' || !std::isalnum(static_cast<unsigned char>(c))) {
      upper = true;
      continue;
    }
    out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    upper = false;
  }
  return out;
}

const char* MjObjName(mjtObj type) {
  switch (type) {
    case mjOBJ_BODY: return "mjOBJ_BODY";
    case mjOBJ_SITE: return "mjOBJ_SITE";
    case mjOBJ_GEOM: return "mjOBJ_GEOM";
    case mjOBJ_JOINT: return "mjOBJ_JOINT";
    case mjOBJ_ACTUATOR: return "mjOBJ_ACTUATOR";
    case mjOBJ_SENSOR: return "mjOBJ_SENSOR";
    default: return "mjOBJ_UNKNOWN";
  }
}

// Writes the statements that compute typed expressions into C++ locals. Within one block, equal
// subexpressions (equal keys) are computed once.
class ExpressionEmitter {
 public:
  ExpressionEmitter(const std::vector<std::string>& object_names, int* counter)
      : object_names_(object_names), counter_(counter) {}

  void Begin(const std::string& indent) {
    indent_ = indent;
    cache_.clear();
  }
  std::string& code() { return code_; }
  /// Makes `key` resolve to the existing local `name` (a value computed outside this block).
  void Seed(const std::string& key, const std::string& name) { cache_[key] = name; }

  // The name of a local that holds `e` (indexable: e[i], row-major for matrices).
  std::string Emit(const TypedExpression& e) {
    const auto cached = cache_.find(e.key);
    if (cached != cache_.end()) return cached->second;
    const std::string name = Compute(e);
    cache_[e.key] = name;
    return name;
  }

 private:
  std::string Fresh(const char* prefix = "e") { return prefix + Int((*counter_)++); }
  void Line(const std::string& s) { code_ += indent_ + s + "\n"; }
  std::string Id(int object) const { return "id[" + object_names_[object] + "]"; }

  static const char* Field(mjtObj type, const char* body, const char* site, const char* geom) {
    return type == mjOBJ_SITE ? site : type == mjOBJ_GEOM ? geom : body;
  }

  std::string Pointer(const std::string& expression) {
    const std::string name = Fresh();
    Line("const double* " + name + " = " + expression + ";");
    return name;
  }

  std::string Array(int n, const std::string& initializer) {
    const std::string name = Fresh();
    Line("const double " + name + "[" + Int(n) + "] = {" + initializer + "};");
    return name;
  }

  std::string Declare(int n) {
    const std::string name = Fresh();
    Line("double " + name + "[" + Int(n) + "];");
    return name;
  }

  // The mat() node of the object of `e` (shared with any mat() of the same object).
  std::string MatOf(const TypedExpression& e) {
    TypedExpression mat;
    mat.op = Op::kMat;
    mat.shape = {3, 3};
    mat.object = e.object;
    mat.object_type = e.object_type;
    mat.key = std::string("mat_") + ObjectTypeWord(e.object_type) + "_" + object_names_[e.object];
    return Emit(mat);
  }

  // The 6-vector [angular; linear] of mj_objectVelocity or mj_objectAcceleration, world frame.
  std::string Motion(const TypedExpression& e, bool acceleration) {
    const std::string key = std::string(acceleration ? "acceleration_" : "velocity_") +
                            ObjectTypeWord(e.object_type) + "_" + object_names_[e.object];
    const auto cached = cache_.find(key);
    if (cached != cache_.end()) return cached->second;
    const std::string name = Fresh("motion");
    Line("double " + name + "[6];  // [angular; linear], world frame");
    Line(std::string(acceleration ? "mj_objectAcceleration" : "mj_objectVelocity") + "(m, d, " +
         MjObjName(e.object_type) + ", " + Id(e.object) + ", " + name + ", 0);");
    cache_[key] = name;
    return name;
  }

  static std::string At(const std::string& v, const Shape& shape, const std::string& i) {
    return shape.is_scalar() ? v + "[0]" : v + "[" + i + "]";
  }

  std::string Elementwise(const TypedExpression& e, const std::vector<std::string>& a,
                          std::string (*formula)(const std::vector<std::string>&)) {
    const int n = e.shape.size();
    std::vector<std::string> items;
    if (n == 1) {
      for (size_t k = 0; k < a.size(); k++) items.push_back(a[k] + "[0]");
      return Array(1, formula(items));
    }
    for (size_t k = 0; k < a.size(); k++) items.push_back(At(a[k], e.args[k].shape, "i"));
    const std::string name = Declare(n);
    Line("for (int i = 0; i < " + Int(n) + "; i++) " + name + "[i] = " + formula(items) + ";");
    return name;
  }

  std::string Compute(const TypedExpression& e) {
    std::vector<std::string> a;
    const bool object_op = e.op == Op::kPos || e.op == Op::kMat || e.op == Op::kAxis || e.op == Op::kHeading ||
                           e.op == Op::kLinVel || e.op == Op::kAngVel || e.op == Op::kLinAcc ||
                           e.op == Op::kAngAcc || e.op == Op::kSubtreeCom || e.op == Op::kSubtreeLinvel ||
                           e.op == Op::kJointQpos || e.op == Op::kJointQvel || e.op == Op::kActuatorCtrl ||
                           e.op == Op::kSensor;
    if (!object_op) {
      for (const TypedExpression& arg : e.args) a.push_back(Emit(arg));
    }
    const int n = e.shape.size();
    switch (e.op) {
      case Op::kConstant: {
        std::string values;
        for (size_t i = 0; i < e.values.size(); i++) values += (i ? ", " : "") + Number(e.values[i]);
        return Array(n, values);
      }
      case Op::kParameter: return Pointer("parameter + " + Int(e.offset));
      case Op::kQpos: return Pointer("d->qpos");
      case Op::kQvel: return Pointer("d->qvel");
      case Op::kCtrl: return Pointer("d->ctrl");
      case Op::kAct: return Pointer("d->act");
      case Op::kTime: return Array(1, "d->time");
      case Op::kTimeInCost: return Array(1, "context.time_in_cost");
      case Op::kGravity: return Pointer("m->opt.gravity");
      case Op::kPos:
        return Pointer(std::string("d->") + Field(e.object_type, "xpos", "site_xpos", "geom_xpos") + " + 3 * " + Id(e.object));
      case Op::kMat:
        return Pointer(std::string("d->") + Field(e.object_type, "xmat", "site_xmat", "geom_xmat") + " + 9 * " + Id(e.object));
      case Op::kAxis: {
        const std::string R = MatOf(e);
        const std::string k = Int(e.axis);
        return Array(3, R + "[" + k + "], " + R + "[" + Int(3 + e.axis) + "], " + R + "[" + Int(6 + e.axis) + "]");
      }
      case Op::kHeading: {
        const std::string R = MatOf(e);
        const std::string name = Declare(3);
        Line("hmpc::generated::Heading(" + R + ", " + name + ");");
        return name;
      }
      case Op::kAngVel: return Motion(e, false);
      case Op::kLinVel: return Pointer(Motion(e, false) + " + 3");
      case Op::kAngAcc: return Motion(e, true);
      case Op::kLinAcc: {
        // mj_objectAcceleration includes the fictitious upward acceleration that stands for gravity; adding
        // gravity back gives the acceleration itself (zero at rest).
        const std::string v = Motion(e, true);
        return Array(3, v + "[3] + m->opt.gravity[0], " + v + "[4] + m->opt.gravity[1], " + v + "[5] + m->opt.gravity[2]");
      }
      case Op::kSubtreeCom: return Pointer("d->subtree_com + 3 * " + Id(e.object));
      case Op::kSubtreeLinvel: {
        const std::string name = Declare(3);
        Line("hmpc::generated::SubtreeLinvel(m, d, " + Id(e.object) + ", " + name + ");");
        return name;
      }
      case Op::kJointQpos: return Pointer("d->qpos + m->jnt_qposadr[" + Id(e.object) + "]");
      case Op::kJointQvel: return Pointer("d->qvel + m->jnt_dofadr[" + Id(e.object) + "]");
      case Op::kActuatorCtrl: return Pointer("d->ctrl + " + Id(e.object));
      case Op::kSensor: return Pointer("d->sensordata + m->sensor_adr[" + Id(e.object) + "]");
      case Op::kSelect: {
        bool contiguous = true;
        for (size_t i = 1; i < e.components.size(); i++) contiguous = contiguous && e.components[i] == e.components[0] + static_cast<int>(i);
        if (contiguous) return e.components[0] == 0 ? a[0] : Pointer(a[0] + " + " + Int(e.components[0]));
        std::string items;
        for (size_t i = 0; i < e.components.size(); i++) items += (i ? ", " : "") + a[0] + "[" + Int(e.components[i]) + "]";
        return Array(n, items);
      }
      case Op::kConcat: {
        const std::string name = Declare(n);
        int offset = 0;
        for (size_t k = 0; k < a.size(); k++) {
          const int size = e.args[k].shape.size();
          Line("hmpc::generated::Copy(" + name + " + " + Int(offset) + ", " + a[k] + ", " + Int(size) + ");");
          offset += size;
        }
        return name;
      }
      case Op::kNegate: return Elementwise(e, a, [](const std::vector<std::string>& x) { return "-" + x[0]; });
      case Op::kAdd: return Elementwise(e, a, [](const std::vector<std::string>& x) { return x[0] + " + " + x[1]; });
      case Op::kSub: return Elementwise(e, a, [](const std::vector<std::string>& x) { return x[0] + " - " + x[1]; });
      case Op::kMul: return Elementwise(e, a, [](const std::vector<std::string>& x) { return x[0] + " * " + x[1]; });
      case Op::kDiv: return Elementwise(e, a, [](const std::vector<std::string>& x) { return x[0] + " / " + x[1]; });
      case Op::kAbs: return Elementwise(e, a, [](const std::vector<std::string>& x) { return "std::fabs(" + x[0] + ")"; });
      case Op::kSqrt: return Elementwise(e, a, [](const std::vector<std::string>& x) { return "std::sqrt(" + x[0] + ")"; });
      case Op::kSin: return Elementwise(e, a, [](const std::vector<std::string>& x) { return "std::sin(" + x[0] + ")"; });
      case Op::kCos: return Elementwise(e, a, [](const std::vector<std::string>& x) { return "std::cos(" + x[0] + ")"; });
      case Op::kAtan2:
        return Elementwise(e, a, [](const std::vector<std::string>& x) { return "std::atan2(" + x[0] + ", " + x[1] + ")"; });
      case Op::kMin:
        return Elementwise(e, a, [](const std::vector<std::string>& x) { return "std::fmin(" + x[0] + ", " + x[1] + ")"; });
      case Op::kMax:
        return Elementwise(e, a, [](const std::vector<std::string>& x) { return "std::fmax(" + x[0] + ", " + x[1] + ")"; });
      case Op::kClamp:
        return Elementwise(e, a, [](const std::vector<std::string>& x) {
          return "std::fmin(std::fmax(" + x[0] + ", " + x[1] + "), " + x[2] + ")";
        });
      case Op::kMatVec: {
        const std::string name = Declare(n);
        Line("mju_mulMatVec(" + name + ", " + a[0] + ", " + a[1] + ", " + Int(e.args[0].shape.rows) + ", " +
             Int(e.args[0].shape.cols) + ");");
        return name;
      }
      case Op::kMatMat: {
        const std::string name = Declare(n);
        Line("mju_mulMatMat(" + name + ", " + a[0] + ", " + a[1] + ", " + Int(e.args[0].shape.rows) + ", " +
             Int(e.args[0].shape.cols) + ", " + Int(e.args[1].shape.cols) + ");");
        return name;
      }
      case Op::kTranspose: {
        const std::string name = Declare(n);
        Line("mju_transpose(" + name + ", " + a[0] + ", " + Int(e.args[0].shape.rows) + ", " + Int(e.args[0].shape.cols) + ");");
        return name;
      }
      case Op::kDot: return Array(1, "mju_dot(" + a[0] + ", " + a[1] + ", " + Int(e.args[0].shape.size()) + ")");
      case Op::kNorm: return Array(1, "mju_norm(" + a[0] + ", " + Int(e.args[0].shape.size()) + ")");
      case Op::kCross: {
        const std::string name = Declare(3);
        Line("mju_cross(" + name + ", " + a[0] + ", " + a[1] + ");");
        return name;
      }
      case Op::kNormalize: {
        const std::string name = Declare(n);
        Line("hmpc::generated::Normalize(" + a[0] + ", " + Int(n) + ", " + name + ");");
        return name;
      }
      case Op::kSegmentOffset:
      case Op::kSegmentOffsetXY: {
        const std::string name = Declare(n);
        Line(std::string("hmpc::generated::") + (e.op == Op::kSegmentOffset ? "SegmentOffset(" : "SegmentOffsetXY(") +
             a[0] + ", " + a[1] + ", " + a[2] + ", " + name + ");");
        return name;
      }
    }
    return Array(n, "0");
  }

  const std::vector<std::string>& object_names_;
  int* counter_;
  std::string indent_;
  std::string code_;
  std::map<std::string, std::string> cache_;
};

class Generator {
 public:
  explicit Generator(const CompiledBehavior& b) : b_(b) {
    std::map<std::string, int> used;
    for (const ObjectReference& o : b.objects) {
      std::string name = std::string("k") + CamelCase(ObjectTypeWord(o.type)) + CamelCase(o.name);
      if (used[name]++) name += "_" + Int(used[name]);
      object_names_.push_back(name);
    }
  }

  std::string Run() {
    Header();
    Objects();
    Layout();
    ResidualFunction();
    ConditionFunction();
    AlterationFunction();
    Library();
    Footer();
    return out_;
  }

 private:
  void Header() {
    out_ += "// Generated by " + std::string(kCompilerVersion) + " from " + OneLine(b_.source) +
            ". Do not edit: change the YAML and rebuild.\n";
    out_ += "// Content hash " + b_.content_hash + " (spec, robot model " + OneLine(b_.robot) + ", compiler version).\n";
    out_ += "#include <mujoco/mujoco.h>\n\n#include <cmath>\n\n";
    out_ += "#include \"runtime/cost/behavior_library.h\"\n#include \"runtime/cost/generated_support.h\"\n\n";
    ns_ = "hmpc_behavior_" + b_.name + "_" + b_.content_hash;
    out_ += "namespace " + ns_ + " {\nnamespace {\n\n";
  }

  void Objects() {
    out_ += "// The model objects the code refers to (BehaviorLibrary::objects); ids come from the context.\n";
    out_ += "enum Object {\n";
    for (size_t i = 0; i < b_.objects.size(); i++) {
      out_ += "  " + object_names_[i] + " = " + Int(static_cast<int>(i)) + ",  // " + ObjectTypeWord(b_.objects[i].type) +
              " '" + OneLine(b_.objects[i].name) + "'\n";
    }
    out_ += "  kObjectCount = " + Int(static_cast<int>(b_.objects.size())) + "\n};\n\n";
  }

  void Layout() {
    out_ += "// Residual layout: rows, then the expression (named after the first term that uses it).\n";
    for (const ResidualSlot& s : b_.slots) {
      out_ += "//   [" + Int(s.offset) + ", " + Int(s.offset + s.dim) + ")  " + s.label + ": " + OneLine(s.text) + "\n";
    }
    const int slots = static_cast<int>(b_.slots.size());
    out_ += "constexpr int kResidualDim = " + Int(b_.residual_dim) + ";\n";
    out_ += "constexpr int kSlotCount = " + Int(slots) + ";\n";
    out_ += "constexpr int kCostCount = " + Int(static_cast<int>(b_.costs.size())) + ";\n\n";
    out_ += "// The slots each cost uses; the others are left zero, so a cost pays only for its own terms.\n";
    out_ += "constexpr bool kUses[kCostCount][kSlotCount > 0 ? kSlotCount : 1] = {\n";
    for (const CompiledCost& c : b_.costs) {
      out_ += "    {";
      for (int i = 0; i < slots; i++) out_ += std::string(i ? ", " : "") + (c.uses_slot[i] ? "true" : "false");
      if (slots == 0) out_ += "false";
      out_ += "},  // " + c.name + "\n";
    }
    out_ += "};\n";
    out_ += "// Whether a cost needs body accelerations (mj_rnePostConstraint).\n";
    std::string acceleration;
    for (const CompiledCost& c : b_.costs) {
      bool acc = false;
      for (size_t i = 0; i < b_.slots.size(); i++) {
        if (c.uses_slot[i]) acc = acc || UsesAcceleration(b_.slots[i].expression);
      }
      acceleration += std::string(acceleration.empty() ? "" : ", ") + (acc ? "true" : "false");
    }
    out_ += "constexpr bool kNeedsAcceleration[kCostCount] = {" + acceleration + "};\n\n";
  }

  void Prologue(bool uses_parameters) {
    out_ += "  const int* id = context.ids;\n";
    if (uses_parameters) out_ += "  const double* parameter = context.parameters;\n";
    out_ += "  (void)m;\n  (void)d;\n  (void)id;\n";
    if (uses_parameters) out_ += "  (void)parameter;\n";
  }

  // Whether computing `e` is more than pointing at mjData or copying a few values: such subexpressions are
  // worth computing once when several residual slots share them.
  static bool WorthSharing(const TypedExpression& e) {
    switch (e.op) {
      case Op::kConstant: case Op::kParameter: case Op::kQpos: case Op::kQvel: case Op::kCtrl: case Op::kAct:
      case Op::kTime: case Op::kTimeInCost: case Op::kGravity: case Op::kPos: case Op::kMat: case Op::kAxis:
      case Op::kSubtreeCom: case Op::kJointQpos: case Op::kJointQvel:
      case Op::kActuatorCtrl: case Op::kSensor: case Op::kSelect:
        return false;
      default:
        return true;
    }
  }

  struct Shared {
    const TypedExpression* expression;
    std::vector<int> slots;
    std::string name;
  };

  // Post-order (children first), so that a shared value's shared parts are computed before it.
  static void Collect(const TypedExpression& e, int slot, std::vector<Shared>* all) {
    for (const TypedExpression& a : e.args) Collect(a, slot, all);
    if (!WorthSharing(e)) return;
    for (Shared& s : *all) {
      if (s.expression->key == e.key) {
        if (s.slots.back() != slot) s.slots.push_back(slot);
        return;
      }
    }
    all->push_back({&e, {slot}, ""});
  }

  static std::string AnyUses(const std::vector<int>& slots) {
    std::string condition;
    for (int k : slots) condition += (condition.empty() ? "" : " || ") + std::string("kUses[cost][") + Int(k) + "]";
    return condition;
  }

  void ResidualFunction() {
    out_ += "void Residual(const mjModel* m, mjData* d, const hmpc::ResidualContext& context, double* r) {\n";
    out_ += "  const int cost = context.cost_index;\n";
    out_ += "  if (cost < 0 || cost >= kCostCount) {\n    hmpc::generated::Zero(r, kResidualDim);\n    return;\n  }\n";
    Prologue(true);
    out_ += "  if (kNeedsAcceleration[cost] && !context.accelerations_current) mj_rnePostConstraint(m, d);\n";

    std::vector<Shared> all;
    for (size_t i = 0; i < b_.slots.size(); i++) Collect(b_.slots[i].expression, static_cast<int>(i), &all);
    // Values used by several slots, except parts of a larger shared value used by the same slots (a key
    // contains the keys of its parts).
    std::vector<Shared> shared;
    for (const Shared& s : all) {
      if (s.slots.size() < 2) continue;
      bool part = false;
      for (const Shared& t : all) {
        part = part || (&t != &s && t.slots == s.slots && t.expression->key.size() > s.expression->key.size() &&
                        t.expression->key.find(s.expression->key) != std::string::npos);
      }
      if (!part) shared.push_back(s);
    }
    for (size_t k = 0; k < shared.size(); k++) {
      Shared& s = shared[k];
      s.name = "shared" + Int(static_cast<int>(k));
      const int dim = s.expression->shape.size();
      std::string users;
      for (int slot : s.slots) users += (users.empty() ? "" : ", ") + b_.slots[slot].label;
      out_ += "\n  // Shared by " + users + "\n";
      out_ += "  double " + s.name + "[" + Int(dim) + "] = {};\n";
      out_ += "  if (" + AnyUses(s.slots) + ") {\n";
      ExpressionEmitter emitter(object_names_, &counter_);
      emitter.Begin("    ");
      for (size_t j = 0; j < k; j++) emitter.Seed(shared[j].expression->key, shared[j].name);
      const std::string value = emitter.Emit(*s.expression);
      out_ += emitter.code();
      out_ += "    hmpc::generated::Copy(" + s.name + ", " + value + ", " + Int(dim) + ");\n  }\n";
    }

    for (size_t i = 0; i < b_.slots.size(); i++) {
      const ResidualSlot& slot = b_.slots[i];
      out_ += "\n  // " + slot.label + ": " + OneLine(slot.text) + "\n";
      out_ += "  if (kUses[cost][" + Int(static_cast<int>(i)) + "]) {\n";
      ExpressionEmitter emitter(object_names_, &counter_);
      emitter.Begin("    ");
      for (const Shared& s : shared) {
        if (std::find(s.slots.begin(), s.slots.end(), static_cast<int>(i)) != s.slots.end()) {
          emitter.Seed(s.expression->key, s.name);
        }
      }
      const std::string value = emitter.Emit(slot.expression);
      out_ += emitter.code();
      out_ += "    hmpc::generated::Copy(r + " + Int(slot.offset) + ", " + value + ", " + Int(slot.dim) + ");\n";
      out_ += "  } else {\n    hmpc::generated::Zero(r + " + Int(slot.offset) + ", " + Int(slot.dim) + ");\n  }\n";
    }
    out_ += "}\n\n";
  }

  void ConditionFunction() {
    out_ += "// Transition conditions, on data after mj_forward.\n";
    out_ += "void Condition(const mjModel* m, mjData* d, const hmpc::ResidualContext& context, int transition, double* c) {\n";
    Prologue(true);
    out_ += "  (void)c;\n  switch (transition) {\n";
    for (const CompiledCost& cost : b_.costs) {
      for (const CompiledTransition& t : cost.transitions) {
        if (t.definition.condition_dim == 0) continue;
        out_ += "    case " + Int(t.definition.index) + ": {  // " + cost.name + " -> " + b_.costs[t.definition.to_cost].name +
                ": " + OneLine(t.definition.condition) + "\n";
        if (UsesAcceleration(t.condition)) out_ += "      if (!context.accelerations_current) mj_rnePostConstraint(m, d);\n";
        ExpressionEmitter emitter(object_names_, &counter_);
        emitter.Begin("      ");
        const std::string value = emitter.Emit(t.condition);
        out_ += emitter.code();
        out_ += "      hmpc::generated::Copy(c, " + value + ", " + Int(t.definition.condition_dim) + ");\n      return;\n    }\n";
      }
    }
    out_ += "    default:\n      return;\n  }\n}\n\n";
  }

  void AlterationFunction() {
    out_ += "// Alterations: every value is computed before any is assigned, so the assignments are simultaneous.\n";
    out_ += "void Alteration(const mjModel* m, mjData* d, const hmpc::ResidualContext& context, int transition,\n"
            "                double* parameters) {\n";
    Prologue(true);
    out_ += "  (void)parameters;\n  switch (transition) {\n";
    for (const CompiledCost& cost : b_.costs) {
      for (const CompiledTransition& t : cost.transitions) {
        if (t.alterations.empty()) continue;
        out_ += "    case " + Int(t.definition.index) + ": {  // " + cost.name + " -> " + b_.costs[t.definition.to_cost].name + "\n";
        bool acc = false;
        for (const CompiledAlteration& a : t.alterations) acc = acc || UsesAcceleration(a.value);
        if (acc) out_ += "      if (!context.accelerations_current) mj_rnePostConstraint(m, d);\n";
        ExpressionEmitter emitter(object_names_, &counter_);
        emitter.Begin("      ");
        std::vector<std::string> values;
        for (size_t k = 0; k < t.alterations.size(); k++) {
          const CompiledAlteration& a = t.alterations[k];
          const std::string v = emitter.Emit(a.value);
          const std::string copy = "value" + Int(static_cast<int>(k));
          const int dim = a.value.shape.size();
          emitter.code() += "      double " + copy + "[" + Int(dim) + "];  // " +
                            OneLine(t.definition.alterations[k].target) + " = " +
                            OneLine(t.definition.alterations[k].expression) + "\n";
          emitter.code() += "      hmpc::generated::Copy(" + copy + ", " + v + ", " + Int(dim) + ");\n";
          values.push_back(copy);
        }
        out_ += emitter.code();
        for (size_t k = 0; k < t.alterations.size(); k++) {
          const CompiledAlteration& a = t.alterations[k];
          const int dim = a.value.shape.size();
          std::string target;
          if (a.target == CompiledAlteration::Target::kParameter) {
            target = "parameters + " + Int(a.offset);
          } else {
            const std::string mocap = "m->body_mocapid[id[" + object_names_[a.object] + "]]";
            target = a.target == CompiledAlteration::Target::kMocapPos ? "d->mocap_pos + 3 * " + mocap
                                                                        : "d->mocap_quat + 4 * " + mocap;
          }
          out_ += "      hmpc::generated::Copy(" + target + ", " + values[k] + ", " + Int(dim) + ");\n";
        }
        out_ += "      return;\n    }\n";
      }
    }
    out_ += "    default:\n      return;\n  }\n}\n\n";
  }

  void Library() {
    out_ += "hmpc::Norm MakeNorm(hmpc::NormType type, double p0, double p1) {\n";
    out_ += "  hmpc::Norm norm;\n  norm.type = type;\n  norm.parameter = {p0, p1};\n  return norm;\n}\n\n";
    out_ += "hmpc::BehaviorLibrary Make() {\n  hmpc::BehaviorLibrary library;\n";
    out_ += "  library.name = " + Quote(b_.name) + ";\n";
    out_ += "  library.robot_model = " + Quote(b_.robot) + ";\n";
    out_ += "  library.source = " + Quote(b_.source) + ";\n";
    out_ += "  library.content_hash = " + Quote(b_.content_hash) + ";\n";
    out_ += "  library.residual_dim = kResidualDim;\n";
    out_ += "  library.parameter_dim = " + Int(b_.parameter_dim) + ";\n";
    out_ += "  library.residual = Residual;\n  library.condition = Condition;\n  library.alteration = Alteration;\n";
    out_ += "  library.transition_count = " + Int(b_.transition_count) + ";\n";
    out_ += "  library.max_condition_dim = " + Int(b_.max_condition_dim) + ";\n";
    out_ += "  library.default_cost = " + Quote(b_.default_cost) + ";\n";
    const ModelSizes& s = b_.model_sizes;
    out_ += "  library.model_sizes = {" + Int(s.nq) + ", " + Int(s.nv) + ", " + Int(s.nu) + ", " + Int(s.na) + "};  // nq, nv, nu, na (-1: any)\n";
    for (const ObjectReference& o : b_.objects) {
      out_ += "  library.objects.push_back({" + std::string(MjObjName(o.type)) + ", " + Quote(o.name) + ", " + Int(o.size) + "});\n";
    }
    for (const ParameterDefinition& p : b_.parameters) {
      std::string values;
      for (size_t i = 0; i < p.value.size(); i++) values += (i ? ", " : "") + Number(p.value[i]);
      out_ += "  library.parameters.push_back({" + Quote(p.name) + ", " + Int(p.offset) + ", {" + values + "}, " +
              Quote(p.unit) + ", " + Number(p.min) + ", " + Number(p.max) + "});\n";
    }
    for (const CompiledCost& c : b_.costs) {
      out_ += "  {\n    hmpc::CostDefinition cost;\n    cost.name = " + Quote(c.name) + ";\n";
      if (c.max_substep > 0) out_ += "    cost.max_substep = " + Number(c.max_substep) + ";  // " + c.max_substep_origin + "\n";
      for (const CompiledTerm& t : c.terms) {
        const TermDefinition& d = t.definition;
        out_ += "    cost.terms.push_back({" + Quote(d.name) + ", " + Int(d.residual_offset) + ", " + Int(d.dim) +
                ", MakeNorm(hmpc::NormType::" + NormEnumerator(d.norm.type) + ", " + Number(d.norm.parameter[0]) + ", " +
                Number(d.norm.parameter[1]) + "), " + Number(d.weight) + ", " + Number(d.weight_min) + ", " +
                Number(d.weight_max) + ", " + Quote(d.origin) + "});\n";
      }
      for (const CompiledTransition& ct : c.transitions) {
        const TransitionDefinition& t = ct.definition;
        out_ += "    {\n      hmpc::TransitionDefinition t;\n";
        out_ += "      t.index = " + Int(t.index) + ";\n      t.from_cost = " + Int(t.from_cost) + ";\n      t.to_cost = " +
                Int(t.to_cost) + ";  // " + b_.costs[t.to_cost].name + "\n";
        out_ += "      t.condition_dim = " + Int(t.condition_dim) + ";\n      t.condition = " + Quote(t.condition) + ";\n";
        out_ += "      t.measure = hmpc::ConditionMeasure::" + std::string(ConditionMeasureEnumerator(t.measure)) + ";\n";
        out_ += "      t.norm = MakeNorm(hmpc::NormType::" + std::string(NormEnumerator(t.norm.type)) + ", " +
                Number(t.norm.parameter[0]) + ", " + Number(t.norm.parameter[1]) + ");\n";
        out_ += std::string("      t.below = ") + (t.below ? "true" : "false") + ";\n      t.threshold = " + Number(t.threshold) +
                ";\n      t.dwell = " + Number(t.dwell) + ";\n      t.predicted = " + (t.predicted ? "true" : "false") +
                ";\n      t.enabled_by_term = " + Int(t.enabled_by_term) +
                ";\n      t.origin = " + Quote(t.origin) + ";\n";
        if (!t.name.empty()) out_ += "      t.name = " + Quote(t.name) + ";\n";
        for (const AlterationDefinition& a : t.alterations) {
          out_ += "      t.alterations.push_back({" + Quote(a.target) + ", " + Quote(a.expression) + ", " + Int(a.dim) + "});\n";
        }
        out_ += "      cost.transitions.push_back(t);\n    }\n";
      }
      out_ += "    library.costs.push_back(cost);\n  }\n";
    }
    out_ += "  return library;\n}\n\n";
  }

  void Footer() {
    out_ += "}  // namespace\n}  // namespace " + ns_ + "\n\n";
    out_ += "namespace hmpc {\nnamespace behaviors {\n\n";
    out_ += "const BehaviorLibrary& " + b_.name + "_library() {\n";
    out_ += "  static const BehaviorLibrary library = " + ns_ + "::Make();\n  return library;\n}\n\n";
    out_ += "}  // namespace behaviors\n}  // namespace hmpc\n\n";
    out_ += "#ifdef HMPC_BEHAVIOR_SHARED_LIBRARY\n";
    out_ += "extern \"C\" int hmpc_behavior_abi_version() { return hmpc::kBehaviorAbiVersion; }\n";
    out_ += "extern \"C\" const hmpc::BehaviorLibrary* hmpc_behavior_library() { return &hmpc::behaviors::" + b_.name + "_library(); }\n";
    out_ += "#endif\n";
  }

  const CompiledBehavior& b_;
  std::vector<std::string> object_names_;
  std::string out_;
  std::string ns_;
  int counter_ = 0;
};

}  // namespace

std::string GenerateBehaviorSource(const CompiledBehavior& behavior) {
  Generator generator(behavior);
  return generator.Run();
}

std::string GenerateRegistrySource(const std::vector<std::string>& library_names) {
  std::string out = "// Generated by " + std::string(kCompilerVersion) + ": the behaviors compiled into this program.\n";
  out += "#include \"runtime/cost/compiled_behaviors.h\"\n\nnamespace hmpc {\nnamespace behaviors {\n";
  for (const std::string& n : library_names) out += "const BehaviorLibrary& " + n + "_library();\n";
  out += "}  // namespace behaviors\n\nconst std::vector<const BehaviorLibrary*>& CompiledBehaviors() {\n";
  out += "  static const std::vector<const BehaviorLibrary*> all = {";
  for (size_t i = 0; i < library_names.size(); i++) out += (i ? ", " : "") + std::string("&behaviors::") + library_names[i] + "_library()";
  out += "};\n  return all;\n}\n\n}  // namespace hmpc\n";
  return out;
}

}  // namespace compiler
}  // namespace hmpc
