// The seed's operator interface as a window (GLFW, MuJoCo's renderer and mjui): the robot from its newest state
// with the newest plan and the behavior's targets, the planner's status and a live plot of its timing, and the
// operator's controls, whose commands go back to the source. `hmpc view` runs it on a system over LCM and
// `hmpc run SCENARIO --view` on its own closed loop.
#pragma once

#include <mujoco/mujoco.h>

#include <functional>
#include <string>
#include <vector>

#include "runtime/cost/behavior_library.h"
#include "runtime/view/robot_renderer.h"
#include "runtime/view/view_source.h"

namespace hmpc {

/// The window's pixels, written once the window has been open `time` seconds.
struct WindowScreenshot {
  std::string path;  ///< binary PPM
  double time = 0;
};

struct OperatorWindowOptions {
  RenderOptions size = [] {
    RenderOptions o;
    o.width = 960;
    o.height = 540;
    return o;
  }();
  double fps = 30;     ///< the frame-rate cap
  /// The 3D view's rendering resolution as a fraction of the window's (0 < scale <= 1; stretched onto the
  /// window). 0: kSoftwareViewScale on a software renderer (Mesa's llvmpipe), 1 on a GPU.
  double scale = 0;
  double seconds = 0;  ///< closes after this long; 0: when the user closes it (or `stop` says so)
  std::vector<WindowScreenshot> screenshots;
  bool print_layout = false;  ///< prints every control's rectangle once the panel is built (for tests)
  std::string name = "hmpc view";  ///< the window's title and the prefix of what it prints
  /// Called once, when the window has drawn its first frame (`hmpc run --view` starts its run then).
  std::function<void()> on_open;
};

/// The 3D view's scale on a software renderer: a quarter of the pixels to shade.
constexpr double kSoftwareViewScale = 0.5;

/// Starts GLFW. False and why when there is no display (the caller says so in one line and exits 1).
bool OpenDisplay(std::string* error);
void CloseDisplay();

/// Runs the window on the calling thread (the one that called OpenDisplay) until the user closes it, the
/// options' seconds pass or `stop` returns true. `model` is the robot's (a render copy is made); `library` (may
/// be null) gives the weights' ranges, the parameters and the targets. Returns 0, or 1 when the window could
/// not open or a screenshot was not taken. `closed_by_user` (may be null) tells whether the user closed it.
int RunOperatorWindow(ViewSource& source, const mjModel* model, const BehaviorLibrary* library,
                      const OperatorWindowOptions& options, const std::function<bool()>& stop,
                      bool* closed_by_user);

}  // namespace hmpc
