#include "runtime/view/video.h"

#include <sched.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "runtime/view/offscreen_gl.h"
#include "runtime/view/video_encoder.h"

namespace hmpc {
namespace {

std::string List(const std::vector<std::string>& items) {
  std::string list;
  for (const std::string& i : items) list += (list.empty() ? "" : ", ") + i;
  return list;
}

}  // namespace

bool ParseVideoSize(const std::string& text, RenderOptions* options, std::string* error) {
  const size_t x = text.find('x');
  char* end_w = nullptr;
  char* end_h = nullptr;
  const long w = x == std::string::npos ? 0 : std::strtol(text.c_str(), &end_w, 10);
  const long h = x == std::string::npos ? 0 : std::strtol(text.c_str() + x + 1, &end_h, 10);
  if (x == std::string::npos || x == 0 || end_w != text.c_str() + x || x + 1 == text.size() || *end_h != '\0' ||
      w < 16 || w > 4096 || h < 16 || h > 4096 || w % 2 != 0 || h % 2 != 0) {
    *error = "expects WIDTHxHEIGHT in pixels, even, 16 to 4096 a side (for example 640x360), got '" + text + "'";
    return false;
  }
  options->width = static_cast<int>(w);
  options->height = static_cast<int>(h);
  return true;
}

std::unique_ptr<VideoWriter> VideoWriter::Create(const mjModel* model, std::vector<std::string> cost_names,
                                                 const VideoOptions& options, double seconds, std::string* error) {
  if (!VideoEncoder::CheckPath(options.path, error)) return nullptr;
  if (options.render.camera != "track" && mj_name2id(model, mjOBJ_CAMERA, options.render.camera.c_str()) < 0) {
    *error = "the robot has no camera '" + options.render.camera + "' (valid: " + List(CameraChoices(model)) + ")";
    return nullptr;
  }
  return std::unique_ptr<VideoWriter>(new VideoWriter(model, std::move(cost_names), options, seconds));
}

VideoWriter::VideoWriter(const mjModel* model, std::vector<std::string> cost_names, const VideoOptions& options,
                         double seconds)
    : model_(model), cost_names_(std::move(cost_names)), options_(options), frames_(model->nq, seconds, kVideoFps) {
  for (int j = 0; j < model->njnt && base_qpos_ < 0; j++) {
    if (model->jnt_type[j] != mjJNT_FREE) continue;
    base_qpos_ = model->jnt_qposadr[j];
    const char* name = mj_id2name(model, mjOBJ_BODY, model->jnt_bodyid[j]);
    base_name_ = name ? name : "base";
  }
}

VideoWriter::~VideoWriter() {
  recording_done_ = true;
  if (thread_.joinable()) thread_.join();
}

void VideoWriter::StartRendering() {
  if (thread_.joinable()) return;
  idle_priority_ = !recording_done_;
  thread_ = std::thread([this] { RenderLoop(); });
}

std::string VideoWriter::Overlay(int frame) const {
  const int cost = frames_.cost(frame);
  char overlay[320];
  const int n = std::snprintf(overlay, sizeof(overlay), "time\t%.2f s\ncost\t%s", frames_.time(frame),
                              cost >= 0 && cost < static_cast<int>(cost_names_.size()) ? cost_names_[cost].c_str() : "-");
  // The floating base's height (the humanoid's torso), from its free joint's position.
  if (base_qpos_ >= 0 && n > 0 && n < static_cast<int>(sizeof(overlay))) {
    std::snprintf(overlay + n, sizeof(overlay) - n, "\n%s height\t%.3f m", base_name_.c_str(),
                  frames_.qpos(frame)[base_qpos_ + 2]);
  }
  return overlay;
}

void VideoWriter::RenderLoop() {
  if (idle_priority_) {
    // Only for this thread (and the ffmpeg it starts): Linux applies the policy per thread.
    sched_param param{};
    param.sched_priority = 0;
    sched_setscheduler(0, SCHED_IDLE, &param);
  }
  // The context is current on this thread, which renders every frame.
  const std::unique_ptr<OffscreenGl> gl = OffscreenGl::Create(&error_);
  if (!gl) return;
  renderer_ = gl->renderer();
  const std::unique_ptr<RobotRenderer> renderer = RobotRenderer::Create(model_, options_.render, &error_);
  if (!renderer) return;
  std::unique_ptr<VideoEncoder> encoder;  // opened at the first frame: a run that records none writes no file
  while (true) {
    // Read the flag before the count: a frame recorded before the run ended is then in the count.
    const bool done = recording_done_.load();
    const int available = frames_.frames();
    if (rendered_ == available) {
      if (done) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    if (!encoder) {
      encoder = VideoEncoder::Open(options_.path, options_.render.width, options_.render.height, kVideoFps, &error_);
      if (!encoder) return;
    }
    while (rendered_ < available) {
      if (!encoder->Write(renderer->Render(frames_.time(rendered_), frames_.qpos(rendered_), Overlay(rendered_)),
                          &error_)) {
        return;
      }
      rendered_++;
    }
  }
  if (!encoder) {
    error_ = "no frames were recorded for the video '" + options_.path + "'";
    return;
  }
  encoder->Finish(&error_);
}

bool VideoWriter::Finish(VideoReport* report, std::string* error) {
  const auto start = std::chrono::steady_clock::now();
  recording_done_ = true;
  StartRendering();
  if (thread_.joinable()) thread_.join();
  report->frames = rendered_;
  report->dropped = frames_.dropped();
  report->renderer = renderer_;
  report->render_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!error_.empty()) {
    *error = error_;
    return false;
  }
  return true;
}

}  // namespace hmpc
