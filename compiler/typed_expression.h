// A residual expression after checking: every name resolved (to a parameter, a model object or a state
// quantity) and every node's shape known. The code generator turns these into C++.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

namespace hmpc {
namespace compiler {

/// A vector (cols == 1) or a matrix (cols > 1, row-major like MuJoCo's xmat).
struct Shape {
  int rows = 1;
  int cols = 1;
  int size() const { return rows * cols; }
  bool is_matrix() const { return cols > 1; }
  bool is_scalar() const { return rows == 1 && cols == 1; }
};

enum class Op {
  kConstant,     ///< values
  kParameter,    ///< parameter vector slice at `offset`
  kQpos, kQvel, kCtrl, kAct,  ///< the whole vectors of mjData
  kTime,         ///< d->time
  kTimeInCost,   ///< seconds since the active cost was entered
  kGravity,      ///< m->opt.gravity
  kPos, kMat, kAxis, kHeading, kLinVel, kAngVel, kLinAcc, kAngAcc,  ///< of a body, site or geom
  kSubtreeCom, kSubtreeLinvel,  ///< of a body
  kJointQpos, kJointQvel, kActuatorCtrl, kSensor,
  kSelect,       ///< components of args[0]
  kConcat,       ///< args stacked
  kNegate, kAdd, kSub, kMul, kDiv,  ///< elementwise, a scalar operand broadcast
  kMatVec, kMatMat, kTranspose,
  kDot, kCross, kNorm, kNormalize, kAbs, kSqrt, kSin, kCos, kAtan2, kMin, kMax, kClamp,
  kSegmentOffset, kSegmentOffsetXY,
};

struct TypedExpression {
  Op op = Op::kConstant;
  Shape shape;
  std::vector<double> values;   ///< kConstant
  int offset = 0;               ///< kParameter: offset in the parameter vector
  int object = -1;              ///< index into the object table
  mjtObj object_type = mjOBJ_BODY;
  int axis = 0;                 ///< kAxis: 0, 1, 2
  std::vector<int> components;  ///< kSelect
  std::vector<TypedExpression> args;
  std::string key;              ///< canonical text: equal keys compute equal values
};

/// True when `e` needs body accelerations (mj_rnePostConstraint).
bool UsesAcceleration(const TypedExpression& e);
/// True when `e` reads time_in_cost.
bool UsesTimeInCost(const TypedExpression& e);

}  // namespace compiler
}  // namespace hmpc
