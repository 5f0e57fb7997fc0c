// The seed's operator controls in `hmpc view`, drawn with MuJoCo's mjui: pause and resume, what the 3D view
// shows (contacts, the plan, its ghost, the true state beside the estimate), a menu of every cost
// of the running behavior to switch to, a slider for every term weight of the active cost within its declared
// range, and each parameter (a slider for a scalar with a finite range, edit fields otherwise). A change becomes
// the operator command `hmpc op` would send.
#pragma once

#include <mujoco/mujoco.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hmpc/lcmt_operator_command.hpp"
#include "hmpc/lcmt_planner_status.hpp"
#include "runtime/cost/behavior_library.h"

namespace hmpc {

/// What the 3D view draws besides the robot (the panel's checkboxes; mjui reads and writes them as ints).
struct ViewToggles {
  int contacts = 0;  ///< contact points and forces
  int plan = 1;      ///< the newest plan's paths of the torso, hands and feet
  int ghost = 0;     ///< a translucent robot at the plan's last knot
  int truth = 1;     ///< the simulator's true state as a green ghost, when it is on the bus (HMPC_TRUTH)
};

class OperatorPanel {
 public:
  /// `library` (may be null; then the weights' ranges are guessed from their values and no parameters are
  /// shown) must outlive the panel. `rect_id` is the panel's rectangle in the window's mjuiState.
  OperatorPanel(const BehaviorLibrary* library, int rect_id);

  /// Rebuilds the controls when the status names other costs or another active cost, and shows the status's
  /// weights unless the user is moving a slider (`editing`). Redraws into the panel's buffer.
  void Update(const lcmt_planner_status& status, bool editing, const mjuiState& state, mjrContext* context);

  /// Hands a window event to the controls; the command that the change asks for, if any.
  std::optional<lcmt_operator_command> Event(mjuiState* state, mjrContext* context);

  void Render(const mjuiState& state, const mjrContext& context) { mjui_render(&ui_, &state, &context); }

  const ViewToggles& toggles() const { return toggles_; }
  int width() const { return ui_.width; }
  bool built() const { return built_; }
  /// Every control's name ("Planner/Pause", "Cost/stand" for a row of the menu, "Weights of stand/TERM",
  /// "Parameters/NAME") and rectangle in window pixels (origin top left, `bottom` its top edge), for tests
  /// that click them.
  std::vector<std::pair<std::string, mjrRect>> Layout(const mjuiState& state, int window_height) const;

 private:
  void Build(const lcmt_planner_status& status, mjrContext* context);

  const BehaviorLibrary* library_;
  mjUI ui_;
  bool built_ = false;
  int drawn_height_ = -1;  // the panel's height when its buffer was last drawn
  std::vector<std::string> cost_names_;
  std::string active_cost_;
  std::vector<std::string> term_names_;
  int cost_choice_ = 0;
  ViewToggles toggles_;
  mjtNum weights_[mjMAXUIITEM] = {};
  std::vector<std::vector<mjtNum>> parameters_;  // each parameter's values as shown (the library's to begin with)
};

}  // namespace hmpc
