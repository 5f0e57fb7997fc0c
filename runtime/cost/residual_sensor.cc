#include "runtime/cost/residual_sensor.h"

#include <atomic>
#include <cstring>
#include <mutex>

namespace hmpc {
namespace {

// A fixed table of bindings. Entries are written under a mutex and published through the atomic model
// pointer; the callback scans it with acquire loads, so it needs no lock on any thread.
struct Binding {
  std::atomic<const mjModel*> model{nullptr};
  const BehaviorLibrary* library = nullptr;
  std::vector<int> ids;
  int address = -1;
};

constexpr int kMaxBindings = 256;
Binding g_bindings[kMaxBindings];
std::mutex g_bindings_mutex;

const Binding* FindBinding(const mjModel* m) {
  for (const Binding& b : g_bindings) {
    if (b.model.load(std::memory_order_acquire) == m) return &b;
  }
  return nullptr;
}

void SensorCallback(const mjModel* m, mjData* d, int stage) {
  if (stage != mjSTAGE_ACC) return;
  const Binding* binding = FindBinding(m);
  if (!binding) return;
  ResidualContext context;
  context.cost_index = static_cast<int>(d->userdata[kUserdataCostIndex]);
  context.time_in_cost = d->userdata[kUserdataTimeInCost];
  context.parameters = d->userdata + kUserdataParameters;
  context.ids = binding->ids.data();
  // mj_sensorAcc calls mj_rnePostConstraint before the callback when a model has an acceleration-stage user
  // sensor, as the residual sensor is (test_compiled_stand pins this).
  context.accelerations_current = true;
  binding->library->residual(m, d, context, d->sensordata + binding->address);
}

}  // namespace

int ResidualAddress(const mjModel* m) {
  const int id = mj_name2id(m, mjOBJ_SENSOR, kResidualSensorName);
  return id < 0 ? -1 : m->sensor_adr[id];
}

namespace {

// The size an object has in `m`, as ObjectReference::size counts it.
int ObjectSize(const mjModel* m, mjtObj type, int id) {
  switch (type) {
    case mjOBJ_JOINT: {
      const int next = id + 1 < m->njnt ? m->jnt_qposadr[id + 1] : m->nq;
      return next - m->jnt_qposadr[id];
    }
    case mjOBJ_SENSOR:
      return m->sensor_dim[id];
    case mjOBJ_BODY:
      return m->body_mocapid[id] >= 0 ? 1 : 0;
    default:
      return -1;
  }
}

bool SizeMatches(const char* what, int expected, int actual, std::string* why) {
  if (expected < 0 || expected == actual) return true;
  *why = std::string("the behavior code was compiled for a model with ") + what + " = " +
         std::to_string(expected) + ", this model has " + std::to_string(actual) + "; recompile the behavior";
  return false;
}

}  // namespace

bool ResolveObjects(const mjModel* m, const BehaviorLibrary& library, std::vector<int>* ids, std::string* why) {
  ids->clear();
  const ModelSizes& sizes = library.model_sizes;
  if (!SizeMatches("nq", sizes.nq, m->nq, why) || !SizeMatches("nv", sizes.nv, m->nv, why) ||
      !SizeMatches("nu", sizes.nu, m->nu, why) || !SizeMatches("na", sizes.na, m->na, why)) {
    return false;
  }
  for (const ObjectReference& object : library.objects) {
    const int id = mj_name2id(m, object.type, object.name.c_str());
    const char* type = mju_type2Str(object.type);
    if (id < 0) {
      *why = std::string("the model has no ") + (type ? type : "object") + " named '" + object.name + "'";
      return false;
    }
    const int size = ObjectSize(m, object.type, id);
    if (object.size >= 0 && size != object.size) {
      *why = std::string("the ") + (type ? type : "object") + " '" + object.name + "' has size " +
             std::to_string(size) + " in this model, the behavior code assumes " + std::to_string(object.size);
      return false;
    }
    ids->push_back(id);
  }
  return true;
}

void BindResidual(const mjModel* m, const BehaviorLibrary& library, std::vector<int> ids) {
  std::lock_guard<std::mutex> lock(g_bindings_mutex);
  mjcb_sensor = SensorCallback;
  Binding* slot = nullptr;
  for (Binding& b : g_bindings) {
    const mjModel* current = b.model.load(std::memory_order_relaxed);
    if (current == m || (!slot && current == nullptr)) slot = &b;
    if (current == m) break;
  }
  if (!slot) mju_error("hmpc: too many planning models bound at once (limit 256)");
  slot->model.store(nullptr, std::memory_order_release);
  slot->library = &library;
  slot->ids = std::move(ids);
  slot->address = ResidualAddress(m);
  slot->model.store(m, std::memory_order_release);
}

void UnbindResidual(const mjModel* m) {
  std::lock_guard<std::mutex> lock(g_bindings_mutex);
  for (Binding& b : g_bindings) {
    if (b.model.load(std::memory_order_relaxed) == m) b.model.store(nullptr, std::memory_order_release);
  }
}

}  // namespace hmpc
