#include "compiler/expression_checker.h"

#include "compiler/diagnostics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hmpc {
namespace compiler {

int ObjectTable::Add(mjtObj type, const std::string& name, int size) {
  for (size_t i = 0; i < objects_.size(); i++) {
    if (objects_[i].type == type && objects_[i].name == name) return static_cast<int>(i);
  }
  objects_.push_back({type, name, size});
  return static_cast<int>(objects_.size()) - 1;
}

const std::vector<std::string>& BuiltinNames() {
  static const std::vector<std::string> names = {"qpos", "qvel", "ctrl", "act", "time", "time_in_cost",
                                                 "gravity", "com", "pi"};
  return names;
}

const std::vector<std::string>& BuiltinFunctions() {
  static const std::vector<std::string> names = {
      "pos", "mat", "axis_x", "axis_y", "axis_z", "heading", "linvel", "angvel", "linacc", "angacc",
      "subtree_com", "subtree_linvel", "qpos", "qvel", "ctrl", "sensor", "dot", "cross", "norm", "normalize",
      "abs", "sqrt", "sin", "cos", "atan2", "min", "max", "clamp", "transpose", "segment_offset",
      "segment_offset_xy"};
  return names;
}

std::string ShapeName(const Shape& shape) {
  if (shape.is_matrix()) return std::to_string(shape.rows) + "x" + std::to_string(shape.cols) + " matrix";
  if (shape.rows == 1) return "scalar";
  return std::to_string(shape.rows) + "-vector";
}

bool UsesAcceleration(const TypedExpression& e) {
  if (e.op == Op::kLinAcc || e.op == Op::kAngAcc) return true;
  for (const TypedExpression& a : e.args) {
    if (UsesAcceleration(a)) return true;
  }
  return false;
}

bool UsesTimeInCost(const TypedExpression& e) {
  if (e.op == Op::kTimeInCost) return true;
  for (const TypedExpression& a : e.args) {
    if (UsesTimeInCost(a)) return true;
  }
  return false;
}

namespace {

struct CheckError {
  std::string message;
  int position;
};

std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", v);
  return text;
}

Shape Vector(int n) { return Shape{n, 1}; }

class Checker {
 public:
  Checker(const ModelCatalog& model, const NameScope& scope, ObjectTable* objects, ModelSizes* sizes)
      : model_(model), scope_(scope), objects_(objects), sizes_(sizes) {}

  TypedExpression Check(const Expression& e) {
    switch (e.kind) {
      case Expression::Kind::kNumber: return Constant({e.number});
      case Expression::Kind::kName: return Name(e);
      case Expression::Kind::kTypedName:
        Fail(e, "an object reference (" + e.type_name + ":" + e.name + ") is only an argument of functions like pos()");
      case Expression::Kind::kList: return List(e);
      case Expression::Kind::kNegate: {
        TypedExpression a = Check(*e.args[0]);
        if (a.op == Op::kConstant) {
          for (double& v : a.values) v = -v;
          a.key = ConstantKey(a.values);
          return a;
        }
        return Node(Op::kNegate, a.shape, "neg", {std::move(a)});
      }
      case Expression::Kind::kBinary: return Binary(e);
      case Expression::Kind::kCall: return Call(e);
      case Expression::Kind::kSwizzle: return Swizzle(e);
      case Expression::Kind::kIndex: {
        TypedExpression a = Check(*e.args[0]);
        RequireVector(e, a, "an index");
        if (e.index >= a.shape.rows) {
          Fail(e, "index " + std::to_string(e.index) + " is outside a " + ShapeName(a.shape));
        }
        return Select(std::move(a), {e.index});
      }
      case Expression::Kind::kSlice: {
        TypedExpression a = Check(*e.args[0]);
        RequireVector(e, a, "a slice");
        const int end = e.end < 0 ? a.shape.rows : e.end;
        if (e.index >= end || end > a.shape.rows) {
          Fail(e, "slice [" + std::to_string(e.index) + ":" + (e.end < 0 ? "" : std::to_string(e.end)) +
                      "] is empty or outside a " + ShapeName(a.shape));
        }
        std::vector<int> components;
        for (int i = e.index; i < end; i++) components.push_back(i);
        return Select(std::move(a), components);
      }
    }
    Fail(e, "unsupported expression");
  }

 private:
  [[noreturn]] void Fail(const Expression& e, const std::string& message) { throw CheckError{message, e.position}; }

  static std::string ConstantKey(const std::vector<double>& values) {
    std::string key = "[";
    for (size_t i = 0; i < values.size(); i++) key += (i ? "," : "") + Number(values[i]);
    return key + "]";
  }

  static TypedExpression Constant(std::vector<double> values) {
    TypedExpression t;
    t.op = Op::kConstant;
    t.shape = Vector(static_cast<int>(values.size()));
    t.key = ConstantKey(values);
    t.values = std::move(values);
    return t;
  }

  static TypedExpression Node(Op op, Shape shape, const std::string& name, std::vector<TypedExpression> args) {
    TypedExpression t;
    t.op = op;
    t.shape = shape;
    t.key = name + "(";
    for (size_t i = 0; i < args.size(); i++) t.key += (i ? "," : "") + args[i].key;
    t.key += ")";
    t.args = std::move(args);
    return t;
  }

  TypedExpression Select(TypedExpression a, const std::vector<int>& components) {
    if (a.op == Op::kConstant) {
      std::vector<double> values;
      for (int c : components) values.push_back(a.values[c]);
      return Constant(values);
    }
    std::string name = "select";
    for (int c : components) name += "_" + std::to_string(c);
    TypedExpression t = Node(Op::kSelect, Vector(static_cast<int>(components.size())), name, {std::move(a)});
    t.components = components;
    return t;
  }

  void RequireVector(const Expression& e, const TypedExpression& a, const std::string& what) {
    if (a.shape.is_matrix()) Fail(e, what + " needs a vector, found a " + ShapeName(a.shape));
  }

  TypedExpression Whole(Op op, const char* name, int size, int* recorded) {
    *recorded = size;
    TypedExpression t;
    t.op = op;
    t.shape = Vector(size);
    t.key = name;
    return t;
  }

  TypedExpression Name(const Expression& e) {
    const std::string& n = e.name;
    if (n == "qpos") return Whole(Op::kQpos, "qpos", model_.nq, &sizes_->nq);
    if (n == "qvel") return Whole(Op::kQvel, "qvel", model_.nv, &sizes_->nv);
    if (n == "ctrl") return Whole(Op::kCtrl, "ctrl", model_.nu, &sizes_->nu);
    if (n == "act") {
      if (model_.na == 0) Fail(e, "the model has no actuator activations (na = 0)");
      return Whole(Op::kAct, "act", model_.na, &sizes_->na);
    }
    if (n == "time") return Node(Op::kTime, Vector(1), "time", {});
    if (n == "time_in_cost") {
      if (!scope_.allow_time_in_cost) Fail(e, "time_in_cost is not available here");
      return Node(Op::kTimeInCost, Vector(1), "time_in_cost", {});
    }
    if (n == "gravity") return Node(Op::kGravity, Vector(3), "gravity", {});
    if (n == "pi") return Constant({M_PI});
    if (n == "com") {
      TypedExpression t = Node(Op::kSubtreeCom, Vector(3), "com", {});
      t.object = objects_->Add(mjOBJ_BODY, model_.bodies[0], -1);
      t.object_type = mjOBJ_BODY;
      return t;
    }
    const auto parameter = scope_.parameters.find(n);
    if (parameter != scope_.parameters.end()) {
      TypedExpression t = Node(Op::kParameter, Vector(parameter->second.dim), "param_" + n, {});
      t.offset = parameter->second.offset;
      return t;
    }
    if (scope_.residual_names.count(n)) {
      TypedExpression t;
      std::string why;
      if (!scope_.residual(n, &t, &why)) Fail(e, why);
      return t;
    }
    for (const std::string& f : BuiltinFunctions()) {
      if (f == n) Fail(e, "'" + n + "' is a function: write " + n + "(...)");
    }
    std::vector<std::string> candidates = BuiltinNames();
    for (const auto& p : scope_.parameters) candidates.push_back(p.first);
    for (const std::string& r : scope_.residual_names) candidates.push_back(r);
    std::string hint = SuggestName(n, candidates);
    if (model_.Find(mjOBJ_BODY, n) >= 0 || model_.Find(mjOBJ_SITE, n) >= 0) {
      hint = " ('" + n + "' is a model object: use it inside pos(), mat(), linvel(), ...)";
    }
    Fail(e, "unknown name '" + n + "'" + hint);
  }

  TypedExpression List(const Expression& e) {
    std::vector<TypedExpression> items;
    bool all_constant = true;
    for (const auto& a : e.args) {
      items.push_back(Check(*a));
      RequireVector(*a, items.back(), "a list item");
      all_constant = all_constant && items.back().op == Op::kConstant;
    }
    int rows = 0;
    for (const TypedExpression& t : items) rows += t.shape.rows;
    if (all_constant) {
      std::vector<double> values;
      for (const TypedExpression& t : items) values.insert(values.end(), t.values.begin(), t.values.end());
      return Constant(values);
    }
    if (items.size() == 1) return items[0];
    return Node(Op::kConcat, Vector(rows), "concat", std::move(items));
  }

  TypedExpression Binary(const Expression& e) {
    TypedExpression a = Check(*e.args[0]);
    TypedExpression b = Check(*e.args[1]);
    const std::string sa = ShapeName(a.shape), sb = ShapeName(b.shape);
    const bool same = a.shape.rows == b.shape.rows && a.shape.cols == b.shape.cols;
    if (e.op == '*') {
      if (a.shape.is_matrix() && !b.shape.is_matrix() && !b.shape.is_scalar()) {
        if (a.shape.cols != b.shape.rows) Fail(e, "cannot multiply a " + sa + " by a " + sb);
        return Node(Op::kMatVec, Vector(a.shape.rows), "matvec", {std::move(a), std::move(b)});
      }
      if (a.shape.is_matrix() && b.shape.is_matrix()) {
        if (a.shape.cols != b.shape.rows) Fail(e, "cannot multiply a " + sa + " by a " + sb);
        const Shape shape{a.shape.rows, b.shape.cols};
        return Node(Op::kMatMat, shape, "matmat", {std::move(a), std::move(b)});
      }
      if (b.shape.is_matrix() && !a.shape.is_scalar()) {
        Fail(e, "cannot multiply a " + sa + " by a " + sb + " (write transpose(M) * v for v' M)");
      }
    }
    if (!same && !a.shape.is_scalar() && !b.shape.is_scalar()) {
      const char* what = e.op == '+' ? "add" : e.op == '-' ? "subtract" : e.op == '*' ? "multiply" : "divide";
      Fail(e, std::string("cannot ") + what + " a " + sa + " and a " + sb +
                  " (the shapes must match, or one must be a scalar)");
    }
    if (e.op == '/' && b.shape.is_matrix()) Fail(e, "cannot divide by a matrix");
    // What is provably not finite at every state is refused here: at run time it would make the cost inf or
    // NaN, and the planner could only refuse the iteration.
    if (e.op == '/' && b.op == Op::kConstant) {
      for (const double y : b.values) {
        if (y == 0) Fail(*e.args[1], "division by the constant 0: the residual would be inf or NaN at every state");
      }
    }
    const Shape shape = a.shape.is_scalar() ? b.shape : a.shape;
    if (a.op == Op::kConstant && b.op == Op::kConstant) {
      std::vector<double> values(shape.size());
      for (int i = 0; i < shape.size(); i++) {
        const double x = a.values[a.shape.is_scalar() ? 0 : i], y = b.values[b.shape.is_scalar() ? 0 : i];
        values[i] = e.op == '+' ? x + y : e.op == '-' ? x - y : e.op == '*' ? x * y : x / y;
        if (!std::isfinite(values[i])) {
          Fail(e, "this constant expression is not finite (" + std::to_string(values[i]) + ")");
        }
      }
      return Constant(values);
    }
    const Op op = e.op == '+' ? Op::kAdd : e.op == '-' ? Op::kSub : e.op == '*' ? Op::kMul : Op::kDiv;
    const char* name = e.op == '+' ? "add" : e.op == '-' ? "sub" : e.op == '*' ? "mul" : "div";
    return Node(op, shape, name, {std::move(a), std::move(b)});
  }

  TypedExpression Swizzle(const Expression& e) {
    TypedExpression a = Check(*e.args[0]);
    RequireVector(e, a, "component selection");
    std::vector<int> components;
    for (char c : e.name) {
      const int k = c == 'x' ? 0 : c == 'y' ? 1 : c == 'z' ? 2 : c == 'w' ? 3 : -1;
      if (k < 0) Fail(e, "'." + e.name + "': components are x, y, z, w (or use [i] and [a:b])");
      if (k >= a.shape.rows) Fail(e, "'." + e.name + "' selects component " + c + " of a " + ShapeName(a.shape));
      components.push_back(k);
    }
    if (components.size() > 4) Fail(e, "'." + e.name + "': at most four components");
    return Select(std::move(a), components);
  }

  // An MJCF object argument: a bare name is a body or a site (an error when both), or type:name.
  struct ObjectArgument {
    mjtObj type;
    int model_index;
    std::string name;
  };

  ObjectArgument Object(const Expression& call, const Expression& arg, const std::vector<mjtObj>& allowed) {
    // Geoms are taken only as geom:NAME (a geom often shares its body's name), so a bare name means the rest.
    std::vector<mjtObj> bare;
    for (mjtObj t : allowed) {
      if (t != mjOBJ_GEOM || allowed.size() == 1) bare.push_back(t);
    }
    const std::vector<mjtObj>& listed = arg.kind == Expression::Kind::kTypedName ? allowed : bare;
    std::string allowed_words;
    for (size_t i = 0; i < listed.size(); i++) {
      allowed_words += (i == 0 ? "" : i + 1 == listed.size() ? " or " : ", ") + std::string(ObjectTypeWord(listed[i]));
    }
    if (arg.kind == Expression::Kind::kTypedName) {
      mjtObj type = mjOBJ_UNKNOWN;
      for (mjtObj t : {mjOBJ_BODY, mjOBJ_SITE, mjOBJ_GEOM, mjOBJ_JOINT, mjOBJ_ACTUATOR, mjOBJ_SENSOR}) {
        if (arg.type_name == ObjectTypeWord(t)) type = t;
      }
      bool ok = false;
      for (mjtObj t : allowed) ok = ok || t == type;
      if (!ok) Fail(arg, call.name + "() takes a " + allowed_words + ", not a " + arg.type_name);
      const int index = model_.Find(type, arg.name);
      if (index < 0) {
        Fail(arg, "the model has no " + arg.type_name + " named '" + arg.name + "'" +
                      SuggestName(arg.name, model_.Names(type)));
      }
      return {type, index, arg.name};
    }
    if (arg.kind != Expression::Kind::kName) {
      Fail(arg, call.name + "() takes the name of a " + allowed_words + " here");
    }
    std::vector<ObjectArgument> found;
    std::vector<std::string> candidates;
    for (mjtObj t : bare) {
      const int index = model_.Find(t, arg.name);
      if (index >= 0) found.push_back({t, index, arg.name});
      const std::vector<std::string>& names = model_.Names(t);
      candidates.insert(candidates.end(), names.begin(), names.end());
    }
    if (found.size() > 1) {
      Fail(arg, "'" + arg.name + "' is both a " + ObjectTypeWord(found[0].type) + " and a " +
                    ObjectTypeWord(found[1].type) + ": write " + ObjectTypeWord(found[0].type) + ":" + arg.name +
                    " or " + ObjectTypeWord(found[1].type) + ":" + arg.name);
    }
    if (found.empty()) {
      const std::string other_kind = OtherKindHint(arg.name, bare);
      Fail(arg, "the model has no " + allowed_words + " named '" + arg.name + "'" +
                    (other_kind.empty() ? SuggestName(arg.name, candidates) : other_kind));
    }
    return found[0];
  }

  // A name of the model that is an object of another kind than the function takes: what takes that kind.
  std::string OtherKindHint(const std::string& name, const std::vector<mjtObj>& allowed) const {
    struct Use {
      mjtObj type;
      const char* how;
    };
    static const Use kUses[] = {{mjOBJ_JOINT, "qpos(NAME) or qvel(NAME)"},
                                {mjOBJ_ACTUATOR, "ctrl(NAME)"},
                                {mjOBJ_SENSOR, "sensor(NAME)"},
                                {mjOBJ_BODY, "pos(NAME), linvel(NAME), mat(NAME), ..."},
                                {mjOBJ_GEOM, "geom:NAME"}};
    for (const Use& use : kUses) {
      if (std::find(allowed.begin(), allowed.end(), use.type) != allowed.end()) continue;
      if (model_.Find(use.type, name) < 0) continue;
      std::string how = use.how;
      for (size_t at = how.find("NAME"); at != std::string::npos; at = how.find("NAME")) how.replace(at, 4, name);
      return " ('" + name + "' is " + (use.type == mjOBJ_ACTUATOR ? "an " : "a ") + ObjectTypeWord(use.type) +
             ": use " + how + ")";
    }
    return "";
  }

  void Arity(const Expression& e, size_t n) {
    if (e.args.size() != n) {
      Fail(e, e.name + "() takes " + std::to_string(n) + " argument" + (n == 1 ? "" : "s") + ", found " +
                  std::to_string(e.args.size()));
    }
  }

  TypedExpression ObjectNode(Op op, Shape shape, const ObjectArgument& o, int size) {
    TypedExpression t = Node(op, shape, std::string(OpName(op)) + "_" + ObjectTypeWord(o.type) + "_" + o.name, {});
    t.object = objects_->Add(o.type, o.name, size);
    t.object_type = o.type;
    return t;
  }

  static const char* OpName(Op op) {
    switch (op) {
      case Op::kPos: return "pos";
      case Op::kMat: return "mat";
      case Op::kAxis: return "axis";
      case Op::kHeading: return "heading";
      case Op::kLinVel: return "linvel";
      case Op::kAngVel: return "angvel";
      case Op::kLinAcc: return "linacc";
      case Op::kAngAcc: return "angacc";
      case Op::kSubtreeCom: return "subtree_com";
      case Op::kSubtreeLinvel: return "subtree_linvel";
      case Op::kJointQpos: return "qpos";
      case Op::kJointQvel: return "qvel";
      case Op::kActuatorCtrl: return "ctrl";
      case Op::kSensor: return "sensor";
      default: return "op";
    }
  }

  TypedExpression Call(const Expression& e) {
    const std::string& f = e.name;
    const std::vector<mjtObj> frames = {mjOBJ_BODY, mjOBJ_SITE, mjOBJ_GEOM};
    struct ObjectFunction {
      const char* name;
      Op op;
      int rows, cols, axis;
    };
    static const ObjectFunction kObjectFunctions[] = {
        {"pos", Op::kPos, 3, 1, 0},         {"mat", Op::kMat, 3, 3, 0},       {"axis_x", Op::kAxis, 3, 1, 0},
        {"axis_y", Op::kAxis, 3, 1, 1},     {"axis_z", Op::kAxis, 3, 1, 2},   {"heading", Op::kHeading, 3, 1, 0},
        {"linvel", Op::kLinVel, 3, 1, 0},   {"angvel", Op::kAngVel, 3, 1, 0}, {"linacc", Op::kLinAcc, 3, 1, 0},
        {"angacc", Op::kAngAcc, 3, 1, 0}};
    for (const ObjectFunction& of : kObjectFunctions) {
      if (f == of.name) {
        Arity(e, 1);
        const ObjectArgument o = Object(e, *e.args[0], frames);
        TypedExpression t = ObjectNode(of.op, Shape{of.rows, of.cols}, o, -1);
        if (of.op == Op::kAxis) {
          t.axis = of.axis;
          t.key += "_" + std::to_string(of.axis);
        }
        return t;
      }
    }
    if (f == "subtree_com" || f == "subtree_linvel") {
      Arity(e, 1);
      const ObjectArgument o = Object(e, *e.args[0], {mjOBJ_BODY});
      return ObjectNode(f == "subtree_com" ? Op::kSubtreeCom : Op::kSubtreeLinvel, Vector(3), o, -1);
    }
    if (f == "qpos" || f == "qvel") {
      Arity(e, 1);
      const ObjectArgument o = Object(e, *e.args[0], {mjOBJ_JOINT});
      const int qpos_size = model_.joint_qpos_size[o.model_index];
      const int size = f == "qpos" ? qpos_size : model_.joint_qvel_size[o.model_index];
      return ObjectNode(f == "qpos" ? Op::kJointQpos : Op::kJointQvel, Vector(size), o, qpos_size);
    }
    if (f == "ctrl") {
      Arity(e, 1);
      const ObjectArgument o = Object(e, *e.args[0], {mjOBJ_ACTUATOR});
      return ObjectNode(Op::kActuatorCtrl, Vector(1), o, -1);
    }
    if (f == "sensor") {
      Arity(e, 1);
      const ObjectArgument o = Object(e, *e.args[0], {mjOBJ_SENSOR});
      const int dim = model_.sensor_dim[o.model_index];
      return ObjectNode(Op::kSensor, Vector(dim), o, dim);
    }

    bool known = false;
    for (const std::string& name : BuiltinFunctions()) known = known || name == f;
    if (!known) Fail(e, "unknown function '" + f + "'" + SuggestName(f, BuiltinFunctions()));
    std::vector<TypedExpression> args;
    for (const auto& a : e.args) args.push_back(Check(*a));
    auto vector_arg = [&](size_t i, int rows) {
      if (args[i].shape.is_matrix() || (rows > 0 && args[i].shape.rows != rows)) {
        Fail(*e.args[i], f + "() argument " + std::to_string(i + 1) + ": expected a " +
                             (rows > 0 ? ShapeName(Vector(rows)) : std::string("vector")) + ", found a " +
                             ShapeName(args[i].shape));
      }
    };
    auto elementwise = [&](Op op) {
      Arity(e, 1);
      vector_arg(0, -1);
      const Shape shape = args[0].shape;
      return Node(op, shape, f, std::move(args));
    };
    if (f == "dot") {
      Arity(e, 2);
      vector_arg(0, -1);
      vector_arg(1, args[0].shape.rows);
      return Node(Op::kDot, Vector(1), f, std::move(args));
    }
    if (f == "cross") {
      Arity(e, 2);
      vector_arg(0, 3);
      vector_arg(1, 3);
      return Node(Op::kCross, Vector(3), f, std::move(args));
    }
    if (f == "norm") {
      Arity(e, 1);
      vector_arg(0, -1);
      return Node(Op::kNorm, Vector(1), f, std::move(args));
    }
    if (f == "normalize") return elementwise(Op::kNormalize);
    if (f == "abs") return elementwise(Op::kAbs);
    if (f == "sqrt") {
      if (args.size() == 1 && args[0].op == Op::kConstant) {
        for (const double x : args[0].values) {
          if (x < 0) {
            Fail(*e.args[0], "sqrt of the negative constant " + std::to_string(x) + ": the residual would be NaN at every state");
          }
        }
      }
      return elementwise(Op::kSqrt);
    }
    if (f == "sin") return elementwise(Op::kSin);
    if (f == "cos") return elementwise(Op::kCos);
    if (f == "atan2" || f == "min" || f == "max") {
      Arity(e, 2);
      vector_arg(0, -1);
      if (!args[1].shape.is_scalar()) vector_arg(1, args[0].shape.rows);
      const Shape shape = args[0].shape;
      return Node(f == "atan2" ? Op::kAtan2 : f == "min" ? Op::kMin : Op::kMax, shape, f, std::move(args));
    }
    if (f == "clamp") {
      Arity(e, 3);
      vector_arg(0, -1);
      for (size_t i = 1; i < 3; i++) {
        if (!args[i].shape.is_scalar()) vector_arg(i, args[0].shape.rows);
      }
      const Shape shape = args[0].shape;
      return Node(Op::kClamp, shape, f, std::move(args));
    }
    if (f == "transpose") {
      Arity(e, 1);
      if (!args[0].shape.is_matrix()) Fail(*e.args[0], "transpose() takes a matrix, found a " + ShapeName(args[0].shape));
      const Shape shape{args[0].shape.cols, args[0].shape.rows};
      return Node(Op::kTranspose, shape, f, std::move(args));
    }
    if (f == "segment_offset" || f == "segment_offset_xy") {
      Arity(e, 3);
      for (size_t i = 0; i < 3; i++) vector_arg(i, 3);
      return Node(f == "segment_offset" ? Op::kSegmentOffset : Op::kSegmentOffsetXY,
                  Vector(f == "segment_offset" ? 3 : 2), f, std::move(args));
    }
    Fail(e, "unknown function '" + f + "'" + SuggestName(f, BuiltinFunctions()));
  }

  const ModelCatalog& model_;
  const NameScope& scope_;
  ObjectTable* objects_;
  ModelSizes* sizes_;
};

}  // namespace

bool CheckExpression(const Expression& e, const ModelCatalog& model, const NameScope& scope, ObjectTable* objects,
                     ModelSizes* sizes, TypedExpression* out, std::string* error, int* error_position) {
  try {
    Checker checker(model, scope, objects, sizes);
    *out = checker.Check(e);
    return true;
  } catch (const CheckError& failure) {
    *error = failure.message;
    *error_position = failure.position;
    return false;
  }
}

}  // namespace compiler
}  // namespace hmpc
