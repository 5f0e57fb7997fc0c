// A run's video: frames recorded as the run goes (FrameRecorder), rendered headless (OffscreenGl,
// RobotRenderer) with the sim time, the active cost and the floating base's height over each, and encoded by
// ffmpeg (VideoEncoder), on a thread of the writer's own.
#pragma once

#include <mujoco/mujoco.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "runtime/view/frame_recorder.h"
#include "runtime/view/robot_renderer.h"

namespace hmpc {

/// Frames a second of sim time in every video.
constexpr double kVideoFps = 30;

struct VideoOptions {
  std::string path;  ///< .mp4, .mkv or .mov (VideoEncoder::Extensions)
  RenderOptions render;
};

struct VideoReport {
  int frames = 0;             ///< frames in the file
  int dropped = 0;            ///< frames past the recorder's room (a run longer than it was sized for)
  double render_seconds = 0;  ///< wall time of rendering and encoding after the last frame was recorded
  std::string renderer;       ///< OpenGL's renderer
};

/// Parses "WxH" (even sides, 16 to 4096 pixels) into `options`; false and why otherwise.
bool ParseVideoSize(const std::string& text, RenderOptions* options, std::string* error);

class VideoWriter {
 public:
  /// Checks what can be checked before a run (the extension, the camera's name in `model`, the robot the frames
  /// are of) so that a mistake costs no run, and makes room for `seconds` of frames. Null and why.
  static std::unique_ptr<VideoWriter> Create(const mjModel* model, std::vector<std::string> cost_names,
                                             const VideoOptions& options, double seconds, std::string* error);
  ~VideoWriter();  ///< stops rendering; a video not finished is incomplete
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Where the run records its frames (Record on the loop's thread: it neither blocks nor allocates).
  FrameRecorder& frames() { return frames_; }

  /// Starts rendering the frames on the writer's thread as they come, at the lowest scheduling priority
  /// (SCHED_IDLE, which ffmpeg inherits), so that it takes only time the run leaves idle. A lockstep run starts
  /// it before the run; a run on the wall clock does not, and its frames are all rendered by Finish.
  void StartRendering();
  /// Renders the frames not yet rendered (starting the thread if it was not), closes the file and waits for
  /// ffmpeg. False and why: no offscreen OpenGL, no ffmpeg, a write that failed, no frames. Call it once.
  bool Finish(VideoReport* report, std::string* error);

 private:
  VideoWriter(const mjModel* model, std::vector<std::string> cost_names, const VideoOptions& options,
              double seconds);
  void RenderLoop();
  std::string Overlay(int frame) const;

  const mjModel* model_;
  const std::vector<std::string> cost_names_;
  const VideoOptions options_;
  FrameRecorder frames_;
  int base_qpos_ = -1;      // the free joint's position in qpos; -1: none
  std::string base_name_;   // its body's name
  std::thread thread_;
  bool idle_priority_ = false;
  std::atomic<bool> recording_done_{false};
  // Written by the thread, read after it joined.
  int rendered_ = 0;
  std::string error_, renderer_;
};

}  // namespace hmpc
