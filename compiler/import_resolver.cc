#include "compiler/import_resolver.h"

#include <climits>
#include <cstdlib>
#include <map>
#include <set>
#include <vector>

#include "compiler/spec_loader.h"
#include "compiler/yaml_source.h"

namespace hmpc {
namespace compiler {
namespace {

std::string Folder(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "" : path.substr(0, slash + 1);
}

// The file's canonical path (symbolic links and ".." resolved), "" when it does not exist.
std::string Canonical(const std::string& path) {
  char resolved[PATH_MAX];
  return realpath(path.c_str(), resolved) ? std::string(resolved) : std::string();
}

std::string Place(const SourceLocation& where) {
  return where.file + ":" + std::to_string(where.line) + ":" + std::to_string(where.column);
}

class ImportResolver {
 public:
  ImportResolver(BehaviorSpec* spec, Diagnostics* diagnostics, std::string* text)
      : spec_(spec), d_(diagnostics), text_(text) {}

  bool Run() {
    const std::string root = Canonical(spec_->file);
    if (!root.empty()) {
      loaded_.insert(root);
      chain_.push_back(root);
    }
    const std::vector<NamedReference> imports = spec_->imports;
    bool ok = true;
    for (const NamedReference& i : imports) ok = Import(i, Folder(spec_->file)) && ok;
    return CheckNamesUnique() && ok;
  }

 private:
  bool Import(const NamedReference& import, const std::string& folder) {
    const std::string path = !import.name.empty() && import.name[0] == '/' ? import.name : folder + import.name;
    const std::string canonical = Canonical(path);
    if (canonical.empty()) {
      d_->Error(import.location, "imports: cannot open '" + import.name + "' (looked for " + path + ")");
      return false;
    }
    for (size_t k = 0; k < chain_.size(); k++) {
      if (chain_[k] != canonical) continue;
      std::string cycle;
      for (size_t j = k; j < chain_.size(); j++) cycle += chain_[j] + " -> ";
      d_->Error(import.location, "imports form a cycle: " + cycle + canonical);
      return false;
    }
    if (!loaded_.insert(canonical).second) return true;  // imported already, through another file
    YamlSource source;
    if (!LoadYamlSource(path, d_, &source)) return false;
    BehaviorSpec imported;
    const bool read = ReadBehaviorSpec(source, d_, &imported);
    if (!imported.robot.name.empty() && imported.robot.name != spec_->robot.name) {
      d_->Error(import.location, "imports: '" + import.name + "' is for robot '" + imported.robot.name +
                                     "', this file for '" + spec_->robot.name + "'");
      return false;
    }
    *text_ += canonical + '\0' + source.text + '\0';
    spec_->parameters.insert(spec_->parameters.end(), imported.parameters.begin(), imported.parameters.end());
    spec_->residuals.insert(spec_->residuals.end(), imported.residuals.begin(), imported.residuals.end());
    spec_->classes.insert(spec_->classes.end(), imported.classes.begin(), imported.classes.end());
    chain_.push_back(canonical);
    bool ok = read;
    for (const NamedReference& i : imported.imports) ok = Import(i, Folder(path)) && ok;
    chain_.pop_back();
    return ok;
  }

  // One namespace for the files together: a parameter, residual or class name defined in two files is an
  // error at both places (each file alone checked its own duplicates).
  bool CheckNamesUnique() {
    std::map<std::string, SourceLocation> seen;
    bool ok = true;
    auto check = [&](const std::string& kind, const std::string& name, const SourceLocation& where) {
      const auto found = seen.emplace(kind + ' ' + name, where);
      if (found.second || found.first->second.file == where.file) return;
      const SourceLocation& first = found.first->second;
      d_->Error(first, kind + " '" + name + "' is also defined at " + Place(where) + " (an imported file's names "
                                                                                   "and this file's are one set)");
      d_->Error(where, kind + " '" + name + "' is also defined at " + Place(first));
      ok = false;
    };
    for (const ParameterSpec& p : spec_->parameters) check("parameter", p.name, p.location);
    for (const ResidualSpec& r : spec_->residuals) check("residual", r.name, r.location);
    for (const ClassSpec& c : spec_->classes) check("class", c.name, c.location);
    return ok;
  }

  BehaviorSpec* spec_;
  Diagnostics* d_;
  std::string* text_;
  std::set<std::string> loaded_;    // canonical paths of the files loaded (this one included)
  std::vector<std::string> chain_;  // the imports being followed, from this file down
};

}  // namespace

bool ResolveImports(BehaviorSpec* spec, Diagnostics* diagnostics, std::string* imported_text) {
  imported_text->clear();
  if (spec->imports.empty()) return true;
  ImportResolver resolver(spec, diagnostics, imported_text);
  return resolver.Run();
}

}  // namespace compiler
}  // namespace hmpc
