#include "runtime/model/robot_models.h"

#include <cstdio>
#include <cstring>

#include "runtime/cost/residual_sensor.h"

namespace hmpc {
namespace {

std::string Directory(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

std::string BaseName(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

UniqueModel LoadXml(const std::string& path, const mjVFS* vfs, std::string* error) {
  char message[1024] = "";
  mjModel* m = mj_loadXML(path.c_str(), vfs, message, sizeof(message));
  if (!m) *error = "cannot load model '" + path + "': " + message;
  return UniqueModel(m);
}

// Loads `wrapper` (MJCF that includes the robot file) from a virtual file `wrapper_name` beside the robot file,
// so that the robot's own includes and asset paths resolve against its folder as usual.
UniqueModel LoadWrapped(const std::string& robot_path, const std::string& wrapper_name, const std::string& wrapper,
                        std::string* error) {
  std::unique_ptr<mjVFS> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), wrapper_name.c_str(), static_cast<int>(wrapper.size())) != 0) {
    *error = "cannot create the model wrapper " + wrapper_name + " in MuJoCo's virtual file system";
    return nullptr;
  }
  const int index = mj_findFileVFS(vfs.get(), wrapper_name.c_str());
  std::memcpy(vfs->filedata[index], wrapper.data(), wrapper.size());
  UniqueModel m = LoadXml(Directory(robot_path) + "/" + wrapper_name, vfs.get(), error);
  mj_deleteVFS(vfs.get());
  return m;
}

std::string SensorName(const mjModel* m, int id) {
  const char* name = mj_id2name(m, mjOBJ_SENSOR, id);
  return name ? name : "";
}

constexpr char kGroundPatchPrefix[] = "hmpc_ground_patch_";

std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", v);
  return text;
}

// The robot file wrapped with one box per patch on the floor. Priority 1 makes a contact with a patch take the patch's friction and
// condim, whatever the robot's geom says.
UniqueModel LoadWithGroundPatches(const std::string& robot_path, const std::vector<GroundPatch>& patches,
                                  std::string* error) {
  const std::string wrapper_name = "hmpc_simulation_wrapper.xml";
  std::string wrapper = "<mujoco model=\"hmpc simulation model\">\n  <include file=\"" + BaseName(robot_path) +
                        "\"/>\n  <worldbody>\n";
  const double h = kGroundPatchThickness / 2;
  for (size_t i = 0; i < patches.size(); i++) {
    const GroundPatch& p = patches[i];
    wrapper += "    <geom name=\"" + std::string(kGroundPatchPrefix) + std::to_string(i) + "\" type=\"box\" pos=\"" +
               Number(p.center_x) + " " + Number(p.center_y) + " " + Number(h) + "\" size=\"" + Number(p.half_x) +
               " " + Number(p.half_y) + " " + Number(h) + "\" friction=\"" + Number(p.friction) +
               " 0.005 0.0001\" condim=\"3\" priority=\"1\" rgba=\"0.55 0.75 0.95 0.6\"/>\n";
  }
  wrapper += "  </worldbody>\n</mujoco>\n";
  return LoadWrapped(robot_path, wrapper_name, wrapper, error);
}

}  // namespace

bool ChoosePlanningContacts(const RobotDescription* robot, const std::string& robot_model,
                            std::optional<PlanningContacts> choice, PlanningModelOptions* options,
                            std::string* error) {
  options->contacts = choice ? *choice : robot ? robot->contacts : PlanningContacts::kMujoco;
  if (options->contacts != PlanningContacts::kSmooth) return true;
  if (!robot || robot->smooth.geoms.empty()) {
    *error = "robot '" + robot_model + "' has no smooth planning contacts (declare them in a " +
             "behaviors/robots/ description; see spec/robot.md)";
    return false;
  }
  options->smooth = robot->smooth;
  return true;
}

UniqueModel LoadPlanningModel(const std::string& robot_path, const BehaviorLibrary& library,
                              const PlanningModelOptions& options, std::string* error) {
  const std::string wrapper_name = "hmpc_planning_wrapper.xml";
  const bool smooth = options.contacts == PlanningContacts::kSmooth;
  if (smooth && options.smooth.geoms.empty()) {
    *error = "smooth planning contacts need contact geoms (the robot's planning description declares none)";
    return nullptr;
  }
  // A capsule makes two contact spheres, a sphere one: the field has room for the larger count.
  const std::string custom =
      smooth ? "  <custom>\n    <numeric name=\"" + std::string(kSmoothContactNumeric) + "\" size=\"" +
                   std::to_string(SmoothContactNumericSize(2 * static_cast<int>(options.smooth.geoms.size()))) +
                   "\"/>\n  </custom>\n"
             : std::string();
  const std::string wrapper =
      "<mujoco model=\"hmpc planning model\">\n"
      "  <include file=\"" + BaseName(robot_path) + "\"/>\n"
      "  <size nuserdata=\"" + std::to_string(UserdataSize(library)) + "\"/>\n"
      "  <sensor>\n"
      "    <user name=\"" + std::string(kResidualSensorName) + "\" dim=\"" +
      std::to_string(library.residual_dim) +
      "\" needstage=\"acc\" datatype=\"real\" objtype=\"body\" objname=\"world\"/>\n"
      "  </sensor>\n" +
      custom + "</mujoco>\n";
  UniqueModel m = LoadWrapped(robot_path, wrapper_name, wrapper, error);
  if (!m) return nullptr;

  for (int i = 0; i < m->nsensor; i++) {
    if (m->sensor_type[i] == mjSENS_USER && SensorName(m.get(), i) !=
                                                kResidualSensorName) {
      *error = "robot model '" + robot_path + "' has user sensors of its own; hmpc reserves user sensors "
               "for residuals";
      return nullptr;
    }
  }
  for (int i = 0; i < m->ngeom; i++) {
    if (m->geom_solref[2 * i] > 0 && m->geom_solref[2 * i] < options.contact_timeconst) {
      m->geom_solref[2 * i] = options.contact_timeconst;
    }
  }
  m->opt.integrator = options.integrator;
  if (smooth) {
    std::vector<ContactSphere> spheres;
    std::string why;
    if (!ContactSpheres(m.get(), options.smooth, &spheres, &why)) {
      *error = "smooth planning contacts of '" + robot_path + "': " + why;
      return nullptr;
    }
    InstallSmoothContacts(m.get(), options.smooth.parameters, spheres);
  }
  if (!options.self_collisions) {
    // Robot geoms keep their contype and lose their affinity; world geoms accept every type. A pair collides
    // when (contype1 & conaffinity2) || (contype2 & conaffinity1), so only robot-world pairs remain.
    for (int i = 0; i < m->ngeom; i++) {
      if (m->body_rootid[m->geom_bodyid[i]] == 0) {
        if (m->geom_contype[i] || m->geom_conaffinity[i]) m->geom_conaffinity[i] = ~0;
      } else {
        m->geom_conaffinity[i] = 0;
      }
    }
  }
  return m;
}

UniqueModel LoadSimulationModel(const std::string& robot_path, const SimulationModelOptions& options,
                                std::string* error) {
  UniqueModel m = options.ground_patches.empty() ? LoadXml(robot_path, nullptr, error)
                                                 : LoadWithGroundPatches(robot_path, options.ground_patches, error);
  if (!m) return nullptr;
  m->opt.timestep = options.timestep;
  if (options.contact_timeconst > 0) {
    for (int i = 0; i < m->ngeom; i++) {
      if (m->geom_solref[2 * i] > 0) m->geom_solref[2 * i] = options.contact_timeconst;
    }
  }
  for (int i = 0; i < m->ngeom; i++) {
    if (!IsGroundPatch(m.get(), i)) m->geom_friction[3 * i] *= options.friction_scale;
  }
  if (options.mass_scale != 1.0) {
    for (int i = 0; i < m->nbody; i++) {
      m->body_mass[i] *= options.mass_scale;
      for (int k = 0; k < 3; k++) m->body_inertia[3 * i + k] *= options.mass_scale;
    }
  }
  return m;
}

bool IsGroundPatch(const mjModel* m, int geom) {
  const char* name = mj_id2name(m, mjOBJ_GEOM, geom);
  return name && std::strncmp(name, kGroundPatchPrefix, sizeof(kGroundPatchPrefix) - 1) == 0;
}

UniqueModel CopyModel(const mjModel* m) { return UniqueModel(mj_copyModel(nullptr, m)); }

}  // namespace hmpc
