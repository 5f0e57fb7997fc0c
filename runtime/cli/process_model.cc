#include "runtime/cli/process_model.h"

#include <cstdio>

#include "runtime/model/model_search_path.h"

namespace hmpc {

UniqueModel LoadProcessModel(const std::string& command, const std::string& model_file, std::string* path) {
  std::string error;
  UniqueModel model;
  if (ResolveModelPath(model_file, path, &error)) model = LoadSimulationModel(*path, SimulationModelOptions(), &error);
  if (!model) std::fprintf(stderr, "hmpc %s: error: %s\n", command.c_str(), error.c_str());
  return model;
}

}  // namespace hmpc
