#include "runtime/sim/state_trace.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "runtime/model/robot_models.h"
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

  const std::string csv = std::string(P_tmpdir) + "/hmpc_trace_humanoid_" + std::to_string(getpid()) + ".csv";
  std::string why;
  REQUIRE(trace.Write(csv, {"only"}, &why));
  std::istringstream lines(ReadFile(csv));
  std::string header, row, cell;
  REQUIRE(std::getline(lines, header));
  REQUIRE(std::getline(lines, row));
  std::remove(csv.c_str());
  std::vector<std::string> names, values;
  for (std::istringstream h(header); std::getline(h, cell, ',');) names.push_back(cell);
  for (std::istringstream r(row); std::getline(r, cell, ',');) values.push_back(cell);
  REQUIRE(names.size() == values.size());
  const auto column = [&](const std::string& name) {
    for (size_t i = 0; i < names.size(); i++) {
      if (names[i] == name) return std::stod(values[i]);
    }
    FAIL("no column " << name);
    return 0.0;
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

}  // namespace
}  // namespace hmpc
