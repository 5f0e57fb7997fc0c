// Renders a robot's state to RGB pixels with MuJoCo's renderer, in an OpenGL context the caller made current
// (OffscreenGl, or a window's): the camera that follows the robot or one of the model's cameras, and a text
// overlay in the top left corner.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "runtime/model/robot_models.h"

namespace hmpc {

struct RenderOptions {
  int width = 640;   ///< pixels; even, for video encoders
  int height = 360;
  /// "track": a camera that follows the robot's root body from its side and front; otherwise the name of one
  /// of the model's cameras.
  std::string camera = "track";
};

/// Makes `model`'s look affordable for software OpenGL at video rates, keeping its colours and materials: no
/// multisampling or shadow map, fewer slices for round geoms, and infinite planes drawn as large boxes (MuJoCo
/// draws such a plane as a fine grid, three times the cost of the rest of a frame with llvmpipe). For a copy of
/// the model that only renders.
void PrepareRenderModel(mjModel* model);

/// The camera names RenderOptions::camera accepts for `model`: "track", then the model's cameras in order.
std::vector<std::string> CameraChoices(const mjModel* model);

class RobotRenderer {
 public:
  /// Builds the renderer for `model` (which must outlive it). Null and why when the camera is not one of
  /// CameraChoices (they are listed) or the size is out of [16, 4096].
  static std::unique_ptr<RobotRenderer> Create(const mjModel* model, const RenderOptions& options,
                                               std::string* error);
  ~RobotRenderer();
  RobotRenderer(const RobotRenderer&) = delete;
  RobotRenderer& operator=(const RobotRenderer&) = delete;

  /// Renders the state (`qpos` at `time`; the model's kinematics are computed here) with `overlay` (lines
  /// "label\tvalue") and returns width x height RGB pixels, rows top to bottom.
  const std::vector<uint8_t>& Render(double time, const double* qpos, const std::string& overlay);

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  RobotRenderer() = default;
  // The look is the model's own, with what software OpenGL cannot afford at video rates left out (shadows,
  // reflections, multisampling) and infinite planes drawn as large boxes (see the .cc).
  UniqueModel render_model_;
  UniqueData data_;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
  bool scene_made_ = false, context_made_ = false;
  int track_body_ = -1;  // the body the "track" camera looks at; -1: a camera of the model's
  int width_ = 0, height_ = 0;
  std::vector<uint8_t> flipped_, pixels_;
};

}  // namespace hmpc
