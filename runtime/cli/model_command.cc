// `hmpc model [ROBOT|FILE.yaml] [--json]`: a robot's planning description, checked, with its contact spheres
// resolved in the robot's model.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "runtime/cli/commands.h"
#include "runtime/cli/robot_catalog.h"
#include "runtime/cli/usage_error.h"
#include "runtime/model/model_search_path.h"
#include "runtime/model/robot_models.h"
#include "runtime/util/json_writer.h"

namespace hmpc {
namespace {

std::string Name(const mjModel* m, mjtObj type, int id) {
  const char* name = mj_id2name(m, type, id);
  return name ? name : "#" + std::to_string(id);
}

// To the printed millimetre, so that a rounding residue prints as 0.000, not -0.000.
double Rounded(double x) { return std::round(x * 1000) / 1000 + 0.0; }

int LimitedJoints(const mjModel* m) {
  int n = 0;
  for (int j = 0; j < m->njnt; j++) {
    n += m->jnt_limited[j] && (m->jnt_type[j] == mjJNT_HINGE || m->jnt_type[j] == mjJNT_SLIDE);
  }
  return n;
}

}  // namespace

int ModelCommand(const std::vector<std::string>& args) {
  ArgumentCursor cursor(args, "model");
  std::string robot = "humanoid";
  bool json = false;
  bool named = false;
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (a == "--json") {
      json = true;
    } else if (!named && (a.empty() || a[0] != '-')) {
      robot = a;
      named = true;
    } else {
      cursor.Unknown(a, {"ROBOT", "FILE.yaml", "--json"});
    }
  }
  std::string error;
  const std::optional<RobotDescription> description = FindRobot(robot, &error);
  if (!description) {
    if (robot.find('/') != std::string::npos || robot.find(".y") != std::string::npos) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
    throw UsageError("model: " + error);
  }
  const RobotDescription& r = *description;
  std::string path;
  UniqueModel m;
  if (ResolveModelPath(r.model, &path, &error)) m = LoadSimulationModel(path, SimulationModelOptions(), &error);
  if (!m) {
    std::fprintf(stderr, "hmpc model: error: %s\n", error.c_str());
    return 1;
  }
  std::vector<ContactSphere> spheres;
  if (!r.smooth.geoms.empty() && !ContactSpheres(m.get(), r.smooth, &spheres, &error)) {
    std::fprintf(stderr, "%s: error: %s\n", r.file.c_str(), error.c_str());
    return 1;
  }
  const SmoothContactParameters& p = r.smooth.parameters;
  if (json) {
    std::vector<std::string> rows;
    for (const ContactSphere& s : spheres) {
      rows.push_back(JsonObject()
                         .Add("body", Name(m.get(), mjOBJ_BODY, s.body))
                         .Add("pos", std::vector<double>(s.pos, s.pos + 3))
                         .Add("radius", s.radius)
                         .str());
    }
    JsonObject smooth;
    smooth.Add("geoms", static_cast<int>(r.smooth.geoms.size()))
        .Add("stiffness", p.stiffness)
        .Add("dissipation", p.dissipation)
        .Add("smoothing", p.smoothing)
        .Add("friction", p.friction)
        .Add("slip_speed", p.slip_speed)
        .Add("ground_height", p.ground_height)
        .Add("limit_stiffness", p.limit_stiffness)
        .Add("limit_dissipation", p.limit_dissipation)
        .Add("limit_smoothing", p.limit_smoothing)
        .Add("limited_joints", LimitedJoints(m.get()))
        .AddRaw("spheres", rows);
    std::printf("%s\n", JsonObject()
                            .Add("robot", r.name)
                            .Add("file", r.file)
                            .Add("model", path)
                            .Add("planning_contacts", PlanningContactsName(r.contacts))
                            .Add("smooth_contacts", smooth)
                            .str()
                            .c_str());
    return 0;
  }
  std::printf("robot %s (%s): model %s, nq %d, nv %d, nu %d\n", r.name.c_str(), r.file.c_str(), path.c_str(),
              m->nq, m->nv, m->nu);
  std::printf("planning contacts: %s unless --planning-contacts says otherwise\n", PlanningContactsName(r.contacts));
  if (spheres.empty()) {
    std::printf("smooth contacts: none declared\n");
    return 0;
  }
  std::printf("smooth contacts: %zu geoms, %zu contact spheres on the ground plane z = %g m\n", r.smooth.geoms.size(),
              spheres.size(), p.ground_height);
  std::printf("  normal: stiffness %g N/m, dissipation %g s/m, onset smoothing %g m\n", p.stiffness, p.dissipation,
              p.smoothing);
  std::printf("  friction: %g, slip speed %g m/s\n", p.friction, p.slip_speed);
  std::printf("  joint limits (%d limited joints): stiffness %g N m/rad, dissipation %g s/rad, smoothing %g rad\n",
              LimitedJoints(m.get()), p.limit_stiffness, p.limit_dissipation, p.limit_smoothing);
  std::printf("  %-18s %-24s %s\n", "body", "centre (body frame, m)", "radius (m)");
  for (const ContactSphere& s : spheres) {
    char centre[64];
    std::snprintf(centre, sizeof(centre), "%.3f %.3f %.3f", Rounded(s.pos[0]), Rounded(s.pos[1]), Rounded(s.pos[2]));
    std::printf("  %-18s %-24s %.3f\n", Name(m.get(), mjOBJ_BODY, s.body).c_str(), centre, s.radius);
  }
  return 0;
}

}  // namespace hmpc
