// `hmpc estimate`: the state estimator of the LCM system (the seed's section II-A). Turns the robot's sensor
// readings (HMPC_SENSORS) into the state the planner and the controller use (HMPC_STATE), once the
// accelerometer's bias is calibrated, and says how the estimate stands (HMPC_ESTIMATOR).
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "runtime/cli/commands.h"
#include "runtime/cli/process_model.h"
#include "runtime/cli/estimator_flags.h"
#include "runtime/cli/usage_error.h"
#include "runtime/estimation/state_estimator.h"
#include "runtime/system/estimator_node.h"
#include "runtime/model/model_search_path.h"
#include "runtime/model/robot_models.h"
#include "runtime/system/lcm_process.h"
#include "runtime/system/lcm_transport.h"

namespace hmpc {
namespace {

// The node alone: every state it gives goes out at once.
class EstimateProcess {
 public:
  explicit EstimateProcess(EstimatorNode* node) : node_(node) {}
  void OnSensors(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    if (node_->Take(rbuf)) node_->PublishState();
  }

 private:
  EstimatorNode* node_;
};

}  // namespace

int RunEstimate(const std::vector<std::string>& args, lcm::LCM* shared, const StopToken& stop) {
  ArgumentCursor cursor(args, "estimate");
  std::string url, model_file = kDefaultRobotModel;
  EstimatorFlagValues flags;
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (a == "--url") {
      url = cursor.Value(a);
    } else if (a == "--model") {
      model_file = cursor.Value(a);
    } else if (flags.Parse(a, cursor)) {
      continue;
    } else {
      std::vector<std::string> valid = {"--url", "--model"};
      const std::vector<std::string> estimator = EstimatorFlags();
      valid.insert(valid.end(), estimator.begin(), estimator.end());
      cursor.Unknown(a, valid);
    }
  }
  std::string path, error;
  UniqueModel model = LoadProcessModel("estimate", model_file, &path);
  if (!model) return 1;
  const SensorSpec sensors = SensorsOfRobot(model_file);
  const EstimatorOptions& options = flags.options;
  std::unique_ptr<LcmEndpoint> endpoint = LcmEndpoint::Open(shared, url, &error);
  if (!endpoint) {
    std::fprintf(stderr, "hmpc estimate: error: %s\n", error.c_str());
    return 1;
  }
  {
    EstimatorNode node(model.get(), sensors, options, &endpoint->lcm());
    if (!node.ok()) {
      std::fprintf(stderr, "hmpc estimate: error: %s\n", node.why().c_str());
      return 1;
    }
    EstimateProcess process(&node);
    endpoint->Subscribe(kSensorsChannel, &EstimateProcess::OnSensors, &process);
    endpoint->StartHandling();
    std::printf("hmpc estimate: %s, IMU on %s, %zu foot force sensors; calibrates the accelerometer's bias over "
                "%.2f s still, then publishes the state\n", path.c_str(), sensors.imu_body.c_str(),
                sensors.feet.size(), options.calibration_seconds);
    std::fflush(stdout);
    while (!stop.stop_requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      node.CheckSilence(static_cast<int64_t>(flags.silence_ms * 1000));
    }
    endpoint.reset();  // no handler runs after this
    node.Summary();
  }
  return 0;
}

int EstimateCommand(const std::vector<std::string>& args) { return RunEstimate(args, nullptr, StopToken()); }

}  // namespace hmpc
