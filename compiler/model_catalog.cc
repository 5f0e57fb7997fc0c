#include "compiler/model_catalog.h"

#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "runtime/model/model_search_path.h"

namespace hmpc {
namespace compiler {

const std::vector<std::string>& ModelCatalog::Names(mjtObj type) const {
  static const std::vector<std::string> kNone;
  switch (type) {
    case mjOBJ_BODY: return bodies;
    case mjOBJ_SITE: return sites;
    case mjOBJ_GEOM: return geoms;
    case mjOBJ_JOINT: return joints;
    case mjOBJ_ACTUATOR: return actuators;
    case mjOBJ_SENSOR: return sensors;
    default: return kNone;
  }
}

int ModelCatalog::Find(mjtObj type, const std::string& name) const {
  const std::vector<std::string>& names = Names(type);
  for (size_t i = 0; i < names.size(); i++) {
    if (names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<std::string> ModelCatalog::MocapBodies() const {
  std::vector<std::string> names;
  for (size_t i = 0; i < bodies.size(); i++) {
    if (body_is_mocap[i]) names.push_back(bodies[i]);
  }
  return names;
}

const char* ObjectTypeWord(mjtObj type) {
  switch (type) {
    case mjOBJ_BODY: return "body";
    case mjOBJ_SITE: return "site";
    case mjOBJ_GEOM: return "geom";
    case mjOBJ_JOINT: return "joint";
    case mjOBJ_ACTUATOR: return "actuator";
    case mjOBJ_SENSOR: return "sensor";
    default: return "object";
  }
}

namespace {

std::vector<std::string> NamesOf(const mjModel* m, mjtObj type, int count) {
  std::vector<std::string> names;
  for (int i = 0; i < count; i++) {
    const char* name = mj_id2name(m, type, i);
    names.push_back(name ? name : "");
  }
  return names;
}

}  // namespace

bool LoadModelCatalog(const std::string& file, const std::string& spec_directory, ModelCatalog* catalog,
                      std::string* error) {
  std::string path;
  const std::string beside_spec = spec_directory.empty() ? file : spec_directory + "/" + file;
  if (!file.empty() && file[0] != '/' && std::ifstream(beside_spec).good()) {
    path = beside_spec;
  } else if (!ResolveModelPath(file, &path, error)) {
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  // Checking many specs against one robot (hmpc check behaviors/*.yaml) loads it once: MuJoCo's compiler takes
  // most of a check's time. The cache is keyed by path and content, so an edited model is loaded again.
  static std::mutex cache_mutex;
  static std::map<std::string, ModelCatalog> cache;
  {
    std::lock_guard<std::mutex> lock(cache_mutex);
    const auto cached = cache.find(path);
    if (cached != cache.end() && cached->second.text == bytes.str()) {
      *catalog = cached->second;
      return true;
    }
  }
  catalog->path = path;
  catalog->text = bytes.str();

  char message[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, message, sizeof(message));
  if (!m) {
    *error = "MuJoCo cannot load '" + path + "': " + message;
    return false;
  }
  catalog->nq = m->nq;
  catalog->nv = m->nv;
  catalog->nu = m->nu;
  catalog->na = m->na;
  catalog->bodies = NamesOf(m, mjOBJ_BODY, m->nbody);
  catalog->sites = NamesOf(m, mjOBJ_SITE, m->nsite);
  catalog->geoms = NamesOf(m, mjOBJ_GEOM, m->ngeom);
  catalog->joints = NamesOf(m, mjOBJ_JOINT, m->njnt);
  catalog->actuators = NamesOf(m, mjOBJ_ACTUATOR, m->nu);
  catalog->sensors = NamesOf(m, mjOBJ_SENSOR, m->nsensor);
  catalog->joint_qpos_size.clear();
  catalog->joint_qvel_size.clear();
  for (int j = 0; j < m->njnt; j++) {
    const int next_q = j + 1 < m->njnt ? m->jnt_qposadr[j + 1] : m->nq;
    const int next_v = j + 1 < m->njnt ? m->jnt_dofadr[j + 1] : m->nv;
    catalog->joint_qpos_size.push_back(next_q - m->jnt_qposadr[j]);
    catalog->joint_qvel_size.push_back(next_v - m->jnt_dofadr[j]);
  }
  catalog->sensor_dim.assign(m->sensor_dim, m->sensor_dim + m->nsensor);
  catalog->body_is_mocap.clear();
  for (int b = 0; b < m->nbody; b++) catalog->body_is_mocap.push_back(m->body_mocapid[b] >= 0);
  mj_deleteModel(m);
  std::lock_guard<std::mutex> lock(cache_mutex);
  cache[path] = *catalog;
  return true;
}

}  // namespace compiler
}  // namespace hmpc
