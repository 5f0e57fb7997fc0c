// The video's parts: the frame recorder's timing, the headless renderer's pixels, the encoder's refusals.
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "runtime/model/robot_models.h"
#include "runtime/view/frame_recorder.h"
#include "runtime/view/offscreen_gl.h"
#include "runtime/view/robot_renderer.h"
#include "runtime/view/video.h"
#include "runtime/view/video_encoder.h"
#include "test/fixtures/allocation_counter.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

TEST_CASE("frame recorder: a frame every 1/fps of sim time from the first, gaps repeat the state, no allocation",
          "[video]") {
  FrameRecorder frames(2, 0.1, 30);  // room for 4 frames (ceil(3) + 1)
  double qpos[2] = {0, 0};
  const size_t before = test::AllocationCount();
  // 1 kHz steps from 0.001 s, as the closed loop's observer sees them: frames at 0.001, then the first step at
  // or after 0.001 + k / 30.
  for (int step = 1; step <= 70; step++) {
    qpos[0] = step;
    frames.Record(0.001 * step, qpos, step < 40 ? 0 : 1);
  }
  CHECK(test::AllocationCount() == before);
  REQUIRE(frames.frames() == 3);  // 0.001, 0.035, 0.068
  CHECK(frames.time(0) == Approx(0.001));
  CHECK(frames.qpos(0)[0] == 1);
  CHECK(frames.qpos(1)[0] == 35);  // 0.001 + 1/30 = 0.0343: the step at 0.035
  CHECK(frames.qpos(2)[0] == 68);
  CHECK(frames.cost(0) == 0);
  CHECK(frames.cost(2) == 1);
  CHECK(frames.dropped() == 0);
  // A state 0.1 s later (a gap in a log) stands for every frame due by then: one fits, the rest are dropped.
  qpos[0] = 99;
  frames.Record(0.170, qpos, 1);
  REQUIRE(frames.frames() == 4);
  CHECK(frames.qpos(3)[0] == 99);
  CHECK(frames.dropped() == 2);  // frames 4 and 5 (due at 0.134 and 0.168 s)
  // Time going backwards, or not a number, records nothing.
  frames.Record(0.0, qpos, 0);
  frames.Record(std::nan(""), qpos, 0);
  CHECK(frames.frames() == 4);
  CHECK(frames.dropped() == 2);
}

// Whether a pixel is the humanoid's orange (MuJoCo's "self" colour) rather than the blue floor or the dark sky.
bool Orange(const uint8_t* p) { return p[0] > 90 && p[0] > p[1] + 30 && p[1] > p[2]; }

TEST_CASE("robot renderer: the humanoid, headless, in the tracking camera's centre, and a new pose changes the pixels",
          "[video]") {
  std::string error;
  const std::unique_ptr<OffscreenGl> gl = OffscreenGl::Create(&error);
  INFO(error);
  REQUIRE(gl);
  const std::string path = test::RobotModelPath(test::CompiledLibrary("humanoid"));
  char load_error[1000] = "";
  UniqueModel model(mj_loadXML(path.c_str(), nullptr, load_error, sizeof(load_error)));
  REQUIRE(model);
  RenderOptions options;
  options.width = 160;
  options.height = 120;
  const std::unique_ptr<RobotRenderer> renderer = RobotRenderer::Create(model.get(), options, &error);
  INFO(error);
  REQUIRE(renderer);
  std::vector<double> qpos(model->qpos0, model->qpos0 + model->nq);
  const std::vector<uint8_t> standing = renderer->Render(0, qpos.data(), "");
  REQUIRE(standing.size() == 3u * 160 * 120);
  // Not blank: the robot's orange fills part of the middle third, and none of the top rows (the sky).
  int orange_middle = 0, orange_top = 0;
  for (int y = 0; y < 120; y++) {
    for (int x = 0; x < 160; x++) {
      const bool o = Orange(&standing[3 * (160 * y + x)]);
      if (x >= 53 && x < 107 && y >= 20 && y < 110) orange_middle += o;
      if (y < 5) orange_top += o;
    }
  }
  CHECK(orange_middle > 200);
  CHECK(orange_top == 0);
  // Rendering is deterministic: the same state gives the same pixels, so a difference means the robot moved.
  CHECK(renderer->Render(0, qpos.data(), "") == standing);
  qpos[model->jnt_qposadr[mj_name2id(model.get(), mjOBJ_JOINT, "right_shoulder1")]] = 1.2;
  const std::vector<uint8_t> arm_moved = renderer->Render(0, qpos.data(), "");
  long changed = 0;
  for (size_t i = 0; i < standing.size(); i += 3) changed += standing[i] != arm_moved[i];
  CHECK(changed > 50);
  // The overlay draws text over the image.
  CHECK(renderer->Render(0, qpos.data(), "time\t1.00 s") != arm_moved);

  RenderOptions bad = options;
  bad.camera = "nope";
  CHECK_FALSE(RobotRenderer::Create(model.get(), bad, &error));
  CHECK(error == "the model has no camera 'nope' (valid: track, back, side, egocentric)");
  bad = options;
  bad.width = 8;
  CHECK_FALSE(RobotRenderer::Create(model.get(), bad, &error));
  CHECK(error.find("out of [16, 4096]") != std::string::npos);
}

TEST_CASE("video options: sizes, extensions and a missing ffmpeg are refused with the reason", "[video]") {
  RenderOptions render;
  std::string error;
  CHECK(ParseVideoSize("320x240", &render, &error));
  CHECK(render.width == 320);
  CHECK(render.height == 240);
  for (const char* bad : {"320", "x240", "320x", "321x240", "320x240x", "8x8", "320 x 240", "9000x240"}) {
    INFO(bad);
    CHECK_FALSE(ParseVideoSize(bad, &render, &error));
    CHECK(error.find("expects WIDTHxHEIGHT") != std::string::npos);
  }
  CHECK_FALSE(VideoEncoder::Open("/tmp/x.avi", 320, 240, 30, &error));
  CHECK(error == "the video '/tmp/x.avi' needs one of the extensions .mp4, .mkv, .mov");
  CHECK_FALSE(VideoEncoder::Open("/tmp/x.mp4", 321, 240, 30, &error));
  CHECK(error.find("must be even") != std::string::npos);
  // Without ffmpeg on the PATH the encoder says what to install.
  const char* path = std::getenv("PATH");
  const std::string saved = path ? path : "";
  setenv("PATH", "/nonexistent", 1);
  const std::unique_ptr<VideoEncoder> encoder =
      VideoEncoder::Open(std::string(P_tmpdir) + "/hmpc_no_ffmpeg.mp4", 320, 240, 30, &error);
  setenv("PATH", saved.c_str(), 1);
  CHECK_FALSE(encoder);
  CHECK(error.find("videos need Debian's ffmpeg package") != std::string::npos);
}

TEST_CASE("video writer: frames recorded beside the writer's thread all reach the file", "[video]") {
  const std::string path = test::RobotModelPath(test::CompiledLibrary("humanoid"));
  char load_error[1000] = "";
  UniqueModel model(mj_loadXML(path.c_str(), nullptr, load_error, sizeof(load_error)));
  REQUIRE(model);
  VideoOptions options;
  options.path = std::string(P_tmpdir) + "/hmpc_video_test_" + std::to_string(getpid()) + ".mp4";
  options.render.width = 96;
  options.render.height = 64;
  std::string error;
  std::unique_ptr<VideoWriter> writer = VideoWriter::Create(model.get(), {"stand"}, options, 0.5, &error);
  REQUIRE(writer);
  writer->StartRendering();
  std::vector<double> qpos(model->qpos0, model->qpos0 + model->nq);
  for (int step = 1; step <= 500; step++) {
    qpos[0] = 0.001 * step;
    writer->frames().Record(0.001 * step, qpos.data(), 0);
  }
  VideoReport report;
  REQUIRE(writer->Finish(&report, &error));
  CHECK(report.frames == 15);
  CHECK(report.dropped == 0);
  struct stat file {};
  REQUIRE(stat(options.path.c_str(), &file) == 0);
  CHECK(file.st_size > 1000);
  std::remove(options.path.c_str());

  // No frames: no file, and the reason.
  options.path = std::string(P_tmpdir) + "/hmpc_video_empty_" + std::to_string(getpid()) + ".mp4";
  writer = VideoWriter::Create(model.get(), {"stand"}, options, 0.5, &error);
  REQUIRE(writer);
  CHECK_FALSE(writer->Finish(&report, &error));
  CHECK(error.find("no frames were recorded") != std::string::npos);
  CHECK(stat(options.path.c_str(), &file) != 0);
  CHECK_FALSE(VideoWriter::Create(model.get(), {}, VideoOptions{"/tmp/x.gif", {}}, 1, &error));
}

}  // namespace
}  // namespace hmpc
