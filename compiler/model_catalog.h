// What the compiler knows of a robot's MJCF model: its names per object type and the sizes behind them.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

namespace hmpc {
namespace compiler {

/// Names and sizes of one loaded model. Built once per compilation; the model itself is not kept.
struct ModelCatalog {
  std::string path;  ///< the resolved model file
  std::string text;  ///< its bytes (part of the content hash)
  int nq = 0, nv = 0, nu = 0, na = 0;
  std::vector<std::string> bodies, sites, geoms, joints, actuators, sensors;
  std::vector<int> joint_qpos_size, joint_qvel_size;  ///< per joint
  std::vector<int> sensor_dim;                        ///< per sensor
  std::vector<bool> body_is_mocap;                    ///< per body

  /// Index of `name` among the objects of `type` (body, site, geom, joint, actuator, sensor), or -1.
  int Find(mjtObj type, const std::string& name) const;
  /// The names of objects of `type`.
  const std::vector<std::string>& Names(mjtObj type) const;
  /// The names of the mocap bodies.
  std::vector<std::string> MocapBodies() const;
};

/// Resolves `file` (relative to `spec_directory` first, then the model search path) and loads it with
/// MuJoCo. False and why (MuJoCo's own message included) on failure.
bool LoadModelCatalog(const std::string& file, const std::string& spec_directory, ModelCatalog* catalog,
                      std::string* error);

/// "body", "site", ... (the words the spec uses).
const char* ObjectTypeWord(mjtObj type);

}  // namespace compiler
}  // namespace hmpc
