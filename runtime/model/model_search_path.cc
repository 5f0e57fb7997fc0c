#include "runtime/model/model_search_path.h"

#include <sys/stat.h>

#include <cstdlib>

namespace hmpc {
namespace {

bool IsFile(const std::string& path) {
  struct stat info {};
  return stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode);
}

}  // namespace

std::vector<std::string> ModelSearchDirectories() {
  std::vector<std::string> directories;
  if (const char* env = std::getenv("HMPC_MODEL_PATH")) {
    std::string list = env;
    size_t start = 0;
    while (start <= list.size()) {
      const size_t end = list.find(':', start);
      const std::string dir = list.substr(start, end == std::string::npos ? std::string::npos : end - start);
      if (!dir.empty()) directories.push_back(dir);
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  directories.push_back(HMPC_DEFAULT_MODEL_PATH);
  return directories;
}

bool ResolveModelPath(const std::string& file, std::string* path, std::string* error) {
  std::vector<std::string> tried;
  if (IsFile(file)) {
    *path = file;
    return true;
  }
  tried.push_back(file);
  if (file.empty() || file[0] != '/') {
    for (const std::string& dir : ModelSearchDirectories()) {
      const std::string candidate = dir + "/" + file;
      if (IsFile(candidate)) {
        *path = candidate;
        return true;
      }
      tried.push_back(candidate);
    }
  }
  std::string list;
  for (size_t i = 0; i < tried.size(); i++) list += (i ? ", " : "") + tried[i];
  *error = "model file '" + file + "' not found (tried " + list +
           "); pass an existing path, or add its folder to HMPC_MODEL_PATH (colon-separated)";
  if (file == kDefaultRobotModel) *error += "; the default humanoid comes with Debian's libmujoco-samples";
  return false;
}

}  // namespace hmpc
