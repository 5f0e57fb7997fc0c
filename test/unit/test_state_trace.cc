#include "runtime/sim/state_trace.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "runtime/model/robot_models.h"
#include "runtime/sim/estimated_state.h"
#include "runtime/sim/simulated_robot.h"
#include "test/fixtures/allocation_counter.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

bool EndsWith(const std::string& text, const std::string& end) {
  return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The trace's first row by column name (written to a temporary file and read back).
std::map<std::string, double> FirstRow(const StateTrace& trace) {
  const std::string csv = std::string(P_tmpdir) + "/hmpc_trace_row_" + std::to_string(getpid()) + ".csv";
  std::string why;
  REQUIRE(trace.Write(csv, {"only"}, &why));
  std::istringstream lines(ReadFile(csv));
  std::remove(csv.c_str());
  std::string header, row, cell;
  REQUIRE(std::getline(lines, header));
  REQUIRE(std::getline(lines, row));
  std::vector<std::string> names, values;
  for (std::istringstream h(header); std::getline(h, cell, ',');) names.push_back(cell);
  for (std::istringstream r(row); std::getline(r, cell, ',');) values.push_back(cell);
  REQUIRE(names.size() == values.size());
  std::map<std::string, double> columns;
  for (size_t i = 0; i < names.size(); i++) {
    if (names[i] != "cost") columns[names[i]] = std::stod(values[i]);  // the cost is a name
  }
  return columns;
}

TEST_CASE("state trace: a row every interval, with each hinge and slide joint's qpos by name", "[trace]") {
  const std::string path = test::WriteTemporaryModel("trace_cartpole", test::kCartPoleXml);
  char error[1000] = "";
  UniqueModel model(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  REQUIRE(model);
  UniqueData data(mj_makeData(model.get()));
  StateTrace trace(model.get(), 0.05, 0.02);
  const size_t before = test::AllocationCount();
  for (int step = 0; step <= 5; step++) {
    data->time = 0.01 * step;
    data->qpos[0] = 0.1 * step;   // slider
    data->qpos[1] = 0.3 - 0.2 * step;  // pole
    mj_kinematics(model.get(), data.get());
    trace.Record(data.get(), step < 3 ? 0 : 1);
  }
  CHECK(test::AllocationCount() == before);

  const std::string csv = std::string(P_tmpdir) + "/hmpc_trace_test_" + std::to_string(getpid()) + ".csv";
  std::string why;
  REQUIRE(trace.Write(csv, {"first", "second"}, &why));
  std::istringstream lines(ReadFile(csv));
  std::string header, row;
  std::getline(lines, header);
  CHECK(header.rfind("time,cost,torso_z,", 0) == 0);
  CHECK(header.find(",torso_forward_z,pelvis_up_z,head_x,head_y,head_z,pelvis_x,") != std::string::npos);
  CHECK(EndsWith(header, ",left_shin_x,left_shin_y,left_shin_z,qpos_slider,qpos_pole"));
  // Rows at 0, 0.02 and 0.04 s: each ends with the slider's and the pole's positions at that time.
  const char* const expected[][2] = {{"0.000,first,", ",0.0000,0.3000"},
                                     {"0.020,first,", ",0.2000,-0.1000"},
                                     {"0.040,second,", ",0.4000,-0.5000"}};
  for (const auto& e : expected) {
    REQUIRE(std::getline(lines, row));
    CHECK(row.rfind(e[0], 0) == 0);
    CHECK(EndsWith(row, e[1]));
  }
  CHECK_FALSE(std::getline(lines, row));
  std::remove(csv.c_str());
}

TEST_CASE("state trace: the humanoid's limb columns are the named bodies' positions and the pelvis's up axis",
          "[trace]") {
  const std::string model_path = test::RobotModelPath(test::CompiledLibrary("humanoid"));
  char error[1000] = "";
  UniqueModel model(mj_loadXML(model_path.c_str(), nullptr, error, sizeof(error)));
  REQUIRE(model);
  UniqueData data(mj_makeData(model.get()));
  // Tipped and bent, so that no two bodies share a coordinate by the reference pose's symmetry.
  data->qpos[0] = 0.3;
  data->qpos[1] = -0.2;
  data->qpos[3] = std::cos(0.4);
  data->qpos[5] = std::sin(0.4);  // pitched 0.8 rad about y
  for (int i = 7; i < model->nq; i++) data->qpos[i] = 0.05 * (i - 6);
  mj_kinematics(model.get(), data.get());
  StateTrace trace(model.get(), 0.01, 0.01);
  trace.Record(data.get(), 0);

  const std::map<std::string, double> first = FirstRow(trace);
  const auto column = [&](const std::string& name) {
    INFO("column " << name);
    REQUIRE(first.count(name) == 1);
    return first.at(name);
  };
  for (const char* body : {"head", "pelvis", "right_hand", "left_hand", "right_shin", "left_shin"}) {
    const int id = mj_name2id(model.get(), mjOBJ_BODY, body);
    REQUIRE(id >= 0);
    INFO(body);
    const char* const axes[] = {"_x", "_y", "_z"};
    for (int i = 0; i < 3; i++) {
      CHECK(column(body + std::string(axes[i])) == Approx(data->xpos[3 * id + i]).margin(1e-4));
    }
  }
  const int pelvis = mj_name2id(model.get(), mjOBJ_BODY, "pelvis");
  CHECK(column("pelvis_up_z") == Approx(data->xmat[9 * pelvis + 8]).margin(1e-4));
  CHECK(column("pelvis_up_z") < 0.9);  // tipped: not the upright reference pose's 1
}

TEST_CASE("state trace: on the estimate, each row holds the estimated root beside its truth", "[trace]") {
  std::string error;
  UniqueModel model = LoadSimulationModel(test::RobotModelPath(test::CompiledLibrary("humanoid")),
                                          SimulationModelOptions(), &error);
  INFO(error);
  REQUIRE(model);
  SimulatedRobot robot(std::move(model), "torso");
  robot.ResetStanding(1);  // the seed's velocity perturbation: the estimate and the truth differ at first
  EstimatedState estimated(robot, EstimationSetup());
  REQUIRE(estimated.ok());
  estimated.Calibrate(robot);
  State state;
  state.Allocate(robot.model());
  const std::vector<double> ctrl(robot.model()->nu, 0.0);
  for (int i = 0; i < 30; i++) {
    robot.Step(ctrl.data());
    estimated.Read(robot, &state);
  }
  StateTrace trace(robot.model(), 0.01, 0.01, &estimated);
  const size_t before = test::AllocationCount();
  trace.Record(robot.data(), 0);
  CHECK(test::AllocationCount() == before);
  const std::map<std::string, double> row = FirstRow(trace);
  const char* const axes[] = {"x", "y", "z"};
  for (int k = 0; k < 3; k++) {
    INFO("axis " << axes[k]);
    CHECK(row.at(std::string("est_") + axes[k]) == Approx(state.qpos[k]).margin(1e-4));
    CHECK(row.at(std::string("true_") + axes[k]) == Approx(robot.data()->qpos[k]).margin(1e-4));
    CHECK(row.at(std::string("est_v") + axes[k]) == Approx(state.qvel[k]).margin(1e-4));
    CHECK(row.at(std::string("true_v") + axes[k]) == Approx(robot.data()->qvel[k]).margin(1e-4));
  }
  CHECK(row.at("est_confident") == (estimated.status().confident ? 1 : 0));
  CHECK(row.at("est_contacts") == estimated.status().contacts);
  INFO("estimated velocity " << row.at("est_vx") << ", " << row.at("est_vy") << "; true " << row.at("true_vx") << ", "
                               << row.at("true_vy"));
  // The released robot's velocity (the seed's perturbation) is not the estimate's yet.
  CHECK(std::fabs(row.at("est_vx") - row.at("true_vx")) + std::fabs(row.at("est_vy") - row.at("true_vy")) > 1e-3);
}

}  // namespace
}  // namespace hmpc
