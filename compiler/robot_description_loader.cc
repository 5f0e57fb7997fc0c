#include "compiler/robot_description_loader.h"

#include "compiler/model_catalog.h"
#include "compiler/yaml_source.h"

namespace hmpc {
namespace compiler {
namespace {

std::string Directory(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

class DescriptionReader {
 public:
  DescriptionReader(const YamlSource& source, Diagnostics* d) : source_(source), d_(d) {}

  void Read(RobotDescription* r) {
    r->name = FileStem(source_.file);
    r->file = source_.file;
    MappingReader top(source_, source_.root, "robot description", d_);
    if (!top.ok()) return;
    const YAML::Node model = top.Required("model");
    if (model.IsDefined() && ReadString(source_, model, "model", d_, &r->model)) {
      std::string error;
      if (!LoadModelCatalog(r->model, Directory(source_.file), &catalog_, &error)) {
        d_->Error(source_.Where(model), error);
      } else {
        have_catalog_ = true;
      }
    }
    if (const YAML::Node n = top.Optional("planning_contacts"); n.IsDefined()) {
      std::string name;
      if (ReadString(source_, n, "planning_contacts", d_, &name) && !PlanningContactsFromName(name, &r->contacts)) {
        d_->Error(source_.Where(n), "planning_contacts: unknown '" + name + "'" +
                                        SuggestName(name, {"mujoco", "smooth"}));
      }
    }
    const YAML::Node smooth = top.Optional("smooth_contacts");
    if (smooth.IsDefined()) ReadSmooth(smooth, &r->smooth);
    const YAML::Node sensors = top.Optional("sensors");
    if (sensors.IsDefined()) ReadSensors(sensors, &r->sensors);
    top.Finish();
    if (r->contacts == PlanningContacts::kSmooth && !smooth.IsDefined()) {
      d_->Error(source_.Where(source_.root), "planning_contacts: smooth needs a smooth_contacts section");
    }
  }

 private:
  // A number in (min, max] (or [min, max] with `closed`).
  void Number(MappingReader& reader, const std::string& key, double min, double max, bool closed, double* value) {
    const YAML::Node node = reader.Required(key);
    if (!node.IsDefined()) return;
    double v = 0;
    if (!ReadNumber(source_, node, key, d_, &v)) return;
    if (!((closed ? v >= min : v > min) && v <= max)) {
      d_->Error(source_.Where(node), key + ": expected a number in " + (closed ? "[" : "(") + FormatNumber(min) +
                                         ", " + FormatNumber(max) + "], found " + node.Scalar());
      return;
    }
    *value = v;
  }

  // The name of an object of the model (a string it has, else an error with the closest): false when not.
  bool ObjectName(const YAML::Node& node, const std::string& key, mjtObj type, const char* kind, std::string* name) {
    if (!ReadString(source_, node, key, d_, name)) return false;
    if (have_catalog_ && catalog_.Find(type, *name) < 0) {
      d_->Error(source_.Where(node), key + ": the model has no " + kind + " '" + *name + "'" +
                                         SuggestName(*name, catalog_.Names(type)));
      return false;
    }
    return true;
  }

  // A body of the model, when the key is there.
  void Body(MappingReader& reader, const std::string& key, std::string* value) {
    const YAML::Node node = reader.Optional(key);
    if (node.IsDefined()) ObjectName(node, key, mjOBJ_BODY, "body", value);
  }

  // An optional number in [0, max].
  void Spread(MappingReader& reader, const std::string& key, double max, double* value) {
    const YAML::Node node = reader.Optional(key);
    if (!node.IsDefined()) return;
    double v = 0;
    if (!ReadNumber(source_, node, key, d_, &v)) return;
    if (!(v >= 0 && v <= max)) {
      d_->Error(source_.Where(node), key + ": expected a number in [0, " + FormatNumber(max) + "], found " + node.Scalar());
      return;
    }
    *value = v;
  }

  // `sensors:` the simulated robot's sensors and their errors; every key optional (SensorSpec's defaults).
  void ReadSensors(const YAML::Node& node, SensorSpec* s) {
    MappingReader reader(source_, node, "sensors", d_);
    if (!reader.ok()) return;
    Body(reader, "imu_body", &s->imu_body);
    Spread(reader, "accel_noise", 100, &s->accel_noise);
    Spread(reader, "accel_bias", 100, &s->accel_bias);
    Spread(reader, "gyro_noise", 10, &s->gyro_noise);
    Spread(reader, "encoder_position_noise", 1, &s->encoder_position_noise);
    Spread(reader, "encoder_velocity_noise", 10, &s->encoder_velocity_noise);
    Spread(reader, "outlier_probability", 1, &s->outlier_probability);
    Spread(reader, "outlier_magnitude", 1000, &s->outlier_magnitude);
    if (const YAML::Node feet = reader.Optional("feet"); feet.IsDefined()) {
      if (!feet.IsSequence()) {
        d_->Error(source_.Where(feet), "feet: expected a list of body names, found " + NodeKind(feet));
      } else {
        s->feet.clear();
        for (const YAML::Node& f : feet) {
          std::string name;
          if (ObjectName(f, "feet", mjOBJ_BODY, "body", &name)) s->feet.push_back(name);
        }
      }
    }
    reader.Finish();
  }

  void ReadSmooth(const YAML::Node& node, SmoothContactModel* smooth) {
    MappingReader reader(source_, node, "smooth_contacts", d_);
    if (!reader.ok()) return;
    const YAML::Node geoms = reader.Required("geoms");
    if (geoms.IsDefined()) {
      if (!geoms.IsSequence() || geoms.size() == 0) {
        d_->Error(source_.Where(geoms), "geoms: expected a sequence of geom names, found " + NodeKind(geoms));
      } else {
        for (const YAML::Node& g : geoms) {
          std::string name;
          if (!ObjectName(g, "geoms", mjOBJ_GEOM, "geom", &name)) continue;
          for (const std::string& seen : smooth->geoms) {
            if (seen == name) d_->Error(source_.Where(g), "geoms: '" + name + "' is listed twice");
          }
          smooth->geoms.push_back(name);
        }
      }
    }
    SmoothContactParameters& p = smooth->parameters;
    Number(reader, "stiffness", 0, 1e7, false, &p.stiffness);
    Number(reader, "dissipation", 0, 100, true, &p.dissipation);
    Number(reader, "smoothing", 0, 0.1, false, &p.smoothing);
    Number(reader, "friction", 0, 10, true, &p.friction);
    Number(reader, "slip_speed", 0, 10, false, &p.slip_speed);
    if (const YAML::Node n = reader.Optional("ground_height"); n.IsDefined()) {
      ReadNumber(source_, n, "ground_height", d_, &p.ground_height);
    }
    const YAML::Node limits = reader.Required("joint_limits");
    if (limits.IsDefined()) {
      MappingReader l(source_, limits, "joint_limits", d_);
      if (l.ok()) {
        Number(l, "stiffness", 0, 1e7, true, &p.limit_stiffness);
        Number(l, "dissipation", 0, 100, true, &p.limit_dissipation);
        Number(l, "smoothing", 0, 1, false, &p.limit_smoothing);
        l.Finish();
      }
    }
    reader.Finish();
  }

  const YamlSource& source_;
  Diagnostics* d_;
  ModelCatalog catalog_;
  bool have_catalog_ = false;
};

}  // namespace

bool ParseRobotDescription(const std::string& file, const std::string& text, Diagnostics* diagnostics,
                           RobotDescription* description) {
  YamlSource source;
  const int before = diagnostics->error_count();
  if (!ParseYamlSource(file, text, diagnostics, &source)) return false;
  DescriptionReader(source, diagnostics).Read(description);
  return diagnostics->error_count() == before;
}

bool LoadRobotDescriptionFile(const std::string& path, Diagnostics* diagnostics, RobotDescription* description) {
  YamlSource source;
  const int before = diagnostics->error_count();
  if (!LoadYamlSource(path, diagnostics, &source)) return false;
  DescriptionReader(source, diagnostics).Read(description);
  return diagnostics->error_count() == before;
}

}  // namespace compiler
}  // namespace hmpc
