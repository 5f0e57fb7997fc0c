#include "runtime/view/operator_window.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <utility>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "runtime/lcm/policy_message.h"
#include "runtime/model/robot_models.h"
#include "runtime/policy/linear_feedback_policy.h"
#include "runtime/view/operator_panel.h"
#include "runtime/view/plan_overlay.h"
#include "runtime/view/robot_ghost.h"

namespace hmpc {
namespace {

using Clock = std::chrono::steady_clock;

std::string g_glfw_error;  // GLFW reports errors through a C callback
void OnGlfwError(int, const char* description) { g_glfw_error = description ? description : "unknown"; }

// The window's input as mjui reads it (rectangles: 0 the window, 1 the panel, 2 the 3D view), and what its
// events act on; GLFW's callbacks reach it through the window's user pointer.
struct Input {
  mjuiState state{};
  double last_press = 0;
  OperatorPanel* panel = nullptr;
  mjrContext* context = nullptr;
  mjvScene* scene = nullptr;
  mjvCamera* camera = nullptr;
  const mjModel* model = nullptr;
  std::function<void(const lcmt_operator_command&)> request;  // sends (or schedules) a command
};

// Hands the event in `input->state` to the panel, or to the camera when it happened in the 3D view.
void Dispatch(Input* in) {
  mjuiState& s = in->state;
  const bool in_panel = s.dragrect == 1 || (s.dragrect == 0 && s.mouserect == 1) || s.type == mjEVENT_KEY;
  if (in_panel) {
    if (const std::optional<lcmt_operator_command> c = in->panel->Event(&s, in->context)) in->request(*c);
    return;
  }
  if (s.dragrect == 2 && s.type == mjEVENT_MOVE) {
    const int action = s.right ? mjMOUSE_MOVE_V : s.left ? mjMOUSE_ROTATE_V : mjMOUSE_ZOOM;
    mjv_moveCamera(in->model, action, s.dx / s.rect[2].height, -s.dy / s.rect[2].height, in->scene, in->camera);
  } else if (s.type == mjEVENT_SCROLL && s.mouserect == 2) {
    mjv_moveCamera(in->model, mjMOUSE_ZOOM, 0, -0.05 * s.sy, in->scene, in->camera);
  }
}

Input* InputOf(GLFWwindow* window) { return static_cast<Input*>(glfwGetWindowUserPointer(window)); }

void SetRectangles(Input* input, int width, int height, int panel_width) {
  mjuiState& s = input->state;
  s.nrect = 3;
  s.rect[0] = {0, 0, width, height};
  s.rect[1] = {0, 0, std::min(panel_width, width), height};
  s.rect[2] = {s.rect[1].width, 0, std::max(1, width - s.rect[1].width), height};
}

std::string Describe(const lcmt_operator_command& c) {
  char text[256];
  switch (c.kind) {
    case lcmt_operator_command::SWITCH_COST:
      std::snprintf(text, sizeof(text), "switch %s", c.cost.c_str());
      break;
    case lcmt_operator_command::SET_WEIGHT:
      std::snprintf(text, sizeof(text), "weight %s.%s %.6g", c.cost.c_str(), c.term.c_str(),
                    c.values.empty() ? 0.0 : c.values[0]);
      break;
    case lcmt_operator_command::SET_PARAMETER: {
      std::string values;
      for (double v : c.values) values += " " + std::to_string(v);
      std::snprintf(text, sizeof(text), "set %s%s", c.parameter.c_str(), values.c_str());
      break;
    }
    case lcmt_operator_command::PAUSE:
      return "pause";
    default:
      return "resume";
  }
  return text;
}

// Writes the window's pixels (bottom-up RGB from OpenGL) as a binary PPM, rows top to bottom.
bool WritePpm(const std::string& path, const std::vector<uint8_t>& rgb, int width, int height) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  std::fprintf(f, "P6\n%d %d\n255\n", width, height);
  for (int y = height - 1; y >= 0; y--) std::fwrite(rgb.data() + 3 * static_cast<size_t>(width) * y, 1, 3 * width, f);
  return std::fclose(f) == 0;
}

// Draws `text` at the window pixel where the scene's camera sees `position` in the 3D view `view` (as mjr_render
// projects: MuJoCo's frustum, its width from the viewport's aspect), in the window's font.
void DrawLabel(const mjvScene& scene, const mjrRect& view, const std::string& text, const double* position,
               const mjrContext& context) {
  const mjvGLCamera camera = mjv_averageCamera(scene.camera, scene.camera + 1);
  float v[3], right[3];
  for (int k = 0; k < 3; k++) v[k] = static_cast<float>(position[k]) - camera.pos[k];
  right[0] = camera.forward[1] * camera.up[2] - camera.forward[2] * camera.up[1];
  right[1] = camera.forward[2] * camera.up[0] - camera.forward[0] * camera.up[2];
  right[2] = camera.forward[0] * camera.up[1] - camera.forward[1] * camera.up[0];
  const float depth = v[0] * camera.forward[0] + v[1] * camera.forward[1] + v[2] * camera.forward[2];
  if (!(depth > camera.frustum_near) || view.width <= 0 || view.height <= 0) return;
  const float x = camera.frustum_near / depth * (v[0] * right[0] + v[1] * right[1] + v[2] * right[2]);
  const float y = camera.frustum_near / depth * (v[0] * camera.up[0] + v[1] * camera.up[1] + v[2] * camera.up[2]);
  const float half_height = 0.5f * (camera.frustum_top - camera.frustum_bottom);
  const float half_width = half_height * view.width / static_cast<float>(view.height);
  const float fx = (x - (camera.frustum_center - half_width)) / (2 * half_width);
  const float fy = (y - camera.frustum_bottom) / (2 * half_height);
  if (fx < 0 || fx > 1 || fy < 0 || fy > 1) return;
  int width = 8;
  for (const char c : text) width += c > 0 && c < 127 ? context.charWidth[static_cast<int>(c)] : 0;
  const int height = context.charHeight + 4;
  const mjrRect rect = {view.left + static_cast<int>(fx * view.width), view.bottom + static_cast<int>(fy * view.height),
                        std::min(width, view.left + view.width - (view.left + static_cast<int>(fx * view.width))), height};
  if (rect.width <= 0) return;
  mjr_label(rect, mjFONT_NORMAL, text.c_str(), 0, 0, 0, 0.6f, 1, 1, 1, &context);
}

}  // namespace

bool OpenDisplay(std::string* error) {
  glfwSetErrorCallback(OnGlfwError);
  if (glfwInit()) return true;
  *error = g_glfw_error;
  return false;
}

void CloseDisplay() { glfwTerminate(); }

int RunOperatorWindow(ViewSource& source, const mjModel* robot_model, const BehaviorLibrary* library,
                      const OperatorWindowOptions& options, const std::function<bool()>& stop,
                      bool* closed_by_user) {
  if (closed_by_user) *closed_by_user = false;
  const char* name = options.name.c_str();
  const UniqueModel model(mj_copyModel(nullptr, robot_model));
  PrepareRenderModel(model.get());  // the window's own copy: it only renders
  struct Screenshot {
    WindowScreenshot shot;
    bool taken = false;
  };
  std::vector<Screenshot> screenshots;
  for (const WindowScreenshot& s : options.screenshots) screenshots.push_back({s, false});
  const RenderOptions& size = options.size;
  const double fps = options.fps, seconds = options.seconds;
  const bool print_layout = options.print_layout;
  LiveSnapshot live;
  glfwWindowHint(GLFW_SAMPLES, 0);
  GLFWwindow* window = glfwCreateWindow(size.width, size.height, name, nullptr, nullptr);
  if (!window) {
    std::fprintf(stderr, "%s: no window (%s)\n", name, g_glfw_error.c_str());
    return 1;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(0);
  // The 3D view renders into MuJoCo's offscreen buffer, at a scale, and is stretched onto the window: a software
  // renderer's cost grows with the pixels it shades (BENCHMARKS.md). The buffer is as large as the screen, so
  // that the window can grow to it.
  int buffer_width = size.width, buffer_height = size.height;
  if (const GLFWvidmode* mode = glfwGetVideoMode(glfwGetPrimaryMonitor())) {
    buffer_width = std::max(buffer_width, mode->width);
    buffer_height = std::max(buffer_height, mode->height);
  }
  model->vis.global.offwidth = std::min(buffer_width, 4096);
  model->vis.global.offheight = std::min(buffer_height, 4096);

  UniqueData data(mj_makeData(model.get()));
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  mjv_defaultScene(&scene);
  mjv_defaultCamera(&camera);
  mjv_defaultOption(&option);
  mjr_defaultContext(&context);
  mjv_makeScene(model.get(), &scene, 6000);
  mjr_makeContext(model.get(), &context, mjFONTSCALE_100);
  scene.flags[mjRND_SHADOW] = 0;
  scene.flags[mjRND_REFLECTION] = 0;
  const char* gl_renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const std::string renderer = gl_renderer ? gl_renderer : "unknown";
  const bool software = renderer.find("llvmpipe") != std::string::npos || renderer.find("softpipe") != std::string::npos;
  const double scale = options.scale > 0 ? options.scale : software ? kSoftwareViewScale : 1.0;
  // A scaled view renders with a context of its own (its offscreen buffer) and without its labels, which are
  // drawn after it at the window's resolution.
  mjrContext scaled_context;
  mjr_defaultContext(&scaled_context);
  if (scale < 1) mjr_makeContext(model.get(), &scaled_context, mjFONTSCALE_100);
  std::printf("%s: rendering with %s, the 3D view at %g of the window's resolution\n", name, renderer.c_str(), scale);
  std::fflush(stdout);
  // The controls the robot gets from the newest plan, for the contact forces of the state shown.
  LinearFeedbackPolicy control_policy;
  PolicyEvaluator evaluator(model.get());
  camera.type = mjCAMERA_FREE;
  camera.distance = 3.5;
  camera.azimuth = 150;
  camera.elevation = -15;
  int root = model->nbody > 1 ? 1 : 0;
  for (int j = 0; j < model->njnt; j++) {
    if (model->jnt_type[j] == mjJNT_FREE) {
      root = model->jnt_bodyid[j];
      break;
    }
  }
  PlanOverlay plan(model.get());
  // The true state beside the estimate (HMPC_TRUTH on the bus): its ghost's data, and how far the estimate was
  // from it where the feed paired the two by their robot time.
  UniqueData truth_data(mj_makeData(model.get()));
  const float truth_colour[4] = {0.2f, 0.9f, 0.3f, 0.35f};
  long truth_pairs = 0;
  double truth_position_error = 0, truth_velocity_error = 0, truth_position_max = 0, truth_velocity_max = 0;
  // The panel (mjUI, about 1.3 MB) and the figure (about 0.8 MB) live on the heap, not on the stack.
  const std::unique_ptr<OperatorPanel> panel_owner = std::make_unique<OperatorPanel>(library, 1);
  OperatorPanel& panel = *panel_owner;
  Input input;
  const std::unique_ptr<mjvFigure> timing_owner = std::make_unique<mjvFigure>();
  mjvFigure& timing = *timing_owner;
  mjv_defaultFigure(&timing);
  std::snprintf(timing.title, sizeof(timing.title), "planner (ms)");
  std::snprintf(timing.linename[0], sizeof(timing.linename[0]), "iteration");
  std::snprintf(timing.linename[1], sizeof(timing.linename[1]), "policy lag");
  timing.figurergba[3] = 0.5f;
  timing.flg_extend = 1;
  std::vector<double> iteration_history, lag_history;

  // Commands: a slider sends at most every 100 ms while it moves, and its last value when it stops.
  std::map<std::string, std::pair<lcmt_operator_command, Clock::time_point>> pending;
  std::map<std::string, Clock::time_point> last_sent;
  std::vector<int64_t> unanswered;
  const auto send = [&](const lcmt_operator_command& c) {
    const int64_t id = source.Send(c);
    unanswered.push_back(id);
    std::printf("%s: sent %s (id %lld)\n", name, Describe(c).c_str(), static_cast<long long>(id));
    std::fflush(stdout);
  };
  const auto request = [&](const lcmt_operator_command& c) {
    const std::string key = c.kind == lcmt_operator_command::SET_WEIGHT ? "w:" + c.term
                            : c.kind == lcmt_operator_command::SET_PARAMETER ? "p:" + c.parameter : "";
    const auto now = Clock::now();
    if (key.empty() || now - last_sent[key] > std::chrono::milliseconds(100)) {
      send(c);
      if (!key.empty()) last_sent[key] = now;
      pending.erase(key);
    } else {
      pending[key] = {c, now};
    }
  };

  // Events: mjui's state from GLFW's callbacks (pixels from the bottom left, as MuJoCo's rectangles).
  input.panel = &panel;
  input.context = &context;
  input.scene = &scene;
  input.camera = &camera;
  input.model = model.get();
  input.request = request;
  glfwSetWindowUserPointer(window, &input);
  glfwSetCursorPosCallback(window, [](GLFWwindow* w, double x, double y) {
    Input* in = InputOf(w);
    mjuiState& s = in->state;
    const double fy = s.rect[0].height - y;
    s.dx = x - s.x;
    s.dy = fy - s.y;
    s.x = x;
    s.y = fy;
    s.type = mjEVENT_MOVE;
    if (!s.left && !s.right && !s.middle) s.mouserect = mjr_findRect(static_cast<int>(x), static_cast<int>(fy), s.nrect - 1, s.rect + 1) + 1;
    Dispatch(in);
  });
  glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int button, int action, int) {
    Input* in = InputOf(w);
    mjuiState& s = in->state;
    s.left = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    s.right = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
    s.middle = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
    s.button = button == GLFW_MOUSE_BUTTON_RIGHT ? mjBUTTON_RIGHT : button == GLFW_MOUSE_BUTTON_MIDDLE ? mjBUTTON_MIDDLE
                                                                                                     : mjBUTTON_LEFT;
    s.mouserect = mjr_findRect(static_cast<int>(s.x), static_cast<int>(s.y), s.nrect - 1, s.rect + 1) + 1;
    if (action == GLFW_PRESS) {
      const double now = glfwGetTime();
      s.doubleclick = now - in->last_press < 0.25;
      in->last_press = now;
      s.buttontime = now;
      s.type = mjEVENT_PRESS;
      s.dragrect = s.mouserect;
      s.dragbutton = s.button;
      Dispatch(in);
    } else {
      s.type = mjEVENT_RELEASE;
      Dispatch(in);
      s.dragrect = 0;
      s.dragbutton = 0;
    }
  });
  glfwSetScrollCallback(window, [](GLFWwindow* w, double sx, double sy) {
    Input* in = InputOf(w);
    in->state.sx = sx;
    in->state.sy = sy;
    in->state.type = mjEVENT_SCROLL;
    Dispatch(in);
  });
  glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int mods) {
    if (action == GLFW_RELEASE) return;
    Input* in = InputOf(w);
    mjuiState& s = in->state;
    s.type = mjEVENT_KEY;
    s.key = key;
    s.keytime = glfwGetTime();
    s.control = (mods & GLFW_MOD_CONTROL) != 0;
    s.shift = (mods & GLFW_MOD_SHIFT) != 0;
    s.alt = (mods & GLFW_MOD_ALT) != 0;
    Dispatch(in);
  });

  const auto start = Clock::now();
  const auto frame_period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1 / fps));
  auto next_frame = start;
  long frames = 0, last_status_seen = 0;
  bool layout_printed = false;
  std::string operator_line;
  std::vector<uint8_t> pixels;
  while (!glfwWindowShouldClose(window) && !(stop && stop())) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    if (seconds > 0 && elapsed >= seconds) break;
    const long policies_before = live.policies;
    source.Read(&live, true);
    if (live.policies != policies_before) {
      plan.SetPolicy(live.policy);
      std::string why;
      if (!PolicyFromMessage(live.policy, model.get(), &control_policy, &why)) control_policy.knots = 0;
    }
    if (live.statuses != last_status_seen) {
      last_status_seen = live.statuses;
      iteration_history.push_back(live.status.iteration_ms);
      lag_history.push_back(live.status.policy_lag_ms);
      const auto answered = std::find(unanswered.begin(), unanswered.end(), live.status.command_id);
      if (answered != unanswered.end()) {
        operator_line = std::string(live.status.command_accepted ? "accepted: " : "REFUSED: ") + live.status.command_message;
        std::printf("%s: %s\n", name, operator_line.c_str());
        std::fflush(stdout);
        unanswered.erase(unanswered.begin(), answered + 1);
      }
    }
    for (auto it = pending.begin(); it != pending.end();) {
      if (Clock::now() - it->second.second > std::chrono::milliseconds(100)) {
        send(it->second.first);
        last_sent[it->first] = Clock::now();
        it = pending.erase(it);
      } else {
        ++it;
      }
    }

    int width = 0, height = 0;
    glfwGetFramebufferSize(window, &width, &height);
    SetRectangles(&input, width, height, panel.built() ? panel.width() : 0);
    panel.Update(live.status, input.state.dragrect == 1 || !pending.empty(), input.state, &context);
    SetRectangles(&input, width, height, panel.width());

    // The robot as its newest state shows it, the camera on its root's centre of mass.
    // Its contacts' forces are those of the controls the newest plan gives at that state.
    if (live.states > 0 && live.state.nq == model->nq && live.state.nv == model->nv && live.state.na == model->na) {
      mju_copy(data->qpos, live.state.qpos.data(), model->nq);
      mju_copy(data->qvel, live.state.qvel.data(), model->nv);
      mju_copy(data->act, live.state.act.data(), model->na);
      data->time = live.state.time;
      if (control_policy.knots > 0) {
        evaluator.Evaluate(control_policy, data->time, data->qpos, data->qvel, data->act, data->ctrl);
      } else {
        mju_zero(data->ctrl, model->nu);
      }
    }
    mj_forward(model.get(), data.get());
    mju_copy3(camera.lookat, data->subtree_com + 3 * root);
    const mjrRect view = input.state.rect[2];
    const ViewToggles& show = panel.toggles();
    option.flags[mjVIS_CONTACTPOINT] = show.contacts;
    option.flags[mjVIS_CONTACTFORCE] = show.contacts;
    mjv_updateScene(model.get(), data.get(), &option, nullptr, &camera, mjCAT_ALL, &scene);
    plan.AddTo(option, show.plan != 0, show.ghost != 0, &scene);
    const bool truth_fits = live.truths > 0 && live.truth.nq == model->nq && live.truth.nv == model->nv;
    if (truth_fits && show.truth) {
      AddRobotGhost(model.get(), truth_data.get(), option, live.truth.qpos.data(), truth_colour, &scene);
    }
    if (truth_fits && live.truth_paired && live.states > 0) {
      double dp = 0, dv = 0;
      for (int k = 0; k < 3; k++) {
        dp += std::pow(live.state.qpos[k] - live.truth.qpos[k], 2);
        dv += std::pow(live.state.qvel[k] - live.truth.qvel[k], 2);
      }
      truth_position_error = std::sqrt(dp);
      truth_velocity_error = std::sqrt(dv);
      truth_position_max = std::max(truth_position_max, truth_position_error);
      truth_velocity_max = std::max(truth_velocity_max, truth_velocity_error);
      truth_pairs++;
    }
    if (library && live.status.spec_hash == library->content_hash) {
      AddParameterTargets(*library, live.status.parameters, &scene);
    }
    if (scale < 1) {
      mjr_setBuffer(mjFB_OFFSCREEN, &scaled_context);
      const mjrRect buffer = mjr_maxViewport(&scaled_context);
      const mjrRect small = {0, 0, std::max(1, std::min(buffer.width, static_cast<int>(std::lround(view.width * scale)))),
                             std::max(1, std::min(buffer.height, static_cast<int>(std::lround(view.height * scale))))};
      std::vector<std::pair<std::string, std::array<double, 3>>> labels;
      for (int g = 0; g < scene.ngeom; g++) {
        mjvGeom& geom = scene.geoms[g];
        if (!geom.label[0]) continue;
        labels.push_back({geom.label, {geom.pos[0], geom.pos[1], geom.pos[2]}});
        geom.label[0] = '\0';
      }
      mjr_render(small, &scene, &scaled_context);
      mjr_blitBuffer(small, view, 1, 0, &scaled_context);  // stretched with linear filtering
      mjr_setBuffer(mjFB_WINDOW, &context);
      for (const auto& [text, position] : labels) DrawLabel(scene, view, text, position.data(), context);
    } else {
      mjr_render(view, &scene, &context);
    }
    char labels[512], values[768], estimate[96] = "-";
    if (truth_pairs > 0) {
      std::snprintf(estimate, sizeof(estimate), "%.1f cm, %.3f m/s off the truth", 100 * truth_position_error,
                    truth_velocity_error);
    }
    std::snprintf(labels, sizeof(labels),
                  "time\ncost\nplanner\niteration\npolicy lag\nregularization\nstep\nswitches\nlast switch\noperator\n"
                  "estimate");
    std::snprintf(values, sizeof(values), "%.2f s\n%s\n%s, %d threads\n%.1f ms\n%.1f ms\n%.3g\n%.2f\n%d\n%s\n%s\n%s",
                  data->time, live.status.active_cost.c_str(), live.status.paused ? "PAUSED" : "planning",
                  live.status.threads, live.status.iteration_ms, live.status.policy_lag_ms,
                  live.status.regularization, live.status.step, live.status.switch_count,
                  live.status.last_switch.empty() ? "-" : live.status.last_switch.c_str(),
                  operator_line.empty() ? "-" : operator_line.c_str(), estimate);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPRIGHT, view, labels, values, &context);
    // The live plot of the planner's timing, the newest 200 statuses.
    const int n = static_cast<int>(std::min<size_t>(200, iteration_history.size()));
    for (int line = 0; line < 2; line++) {
      const std::vector<double>& h = line == 0 ? iteration_history : lag_history;
      timing.linepnt[line] = n;
      for (int i = 0; i < n; i++) {
        timing.linedata[line][2 * i] = static_cast<float>(i - n + 1);
        timing.linedata[line][2 * i + 1] = static_cast<float>(h[h.size() - n + i]);
      }
    }
    const mjrRect plot = {view.left + view.width - std::min(360, view.width / 3), 0, std::min(360, view.width / 3),
                          std::min(220, view.height / 3)};
    mjr_figure(plot, &timing, &context);
    panel.Render(input.state, context);

    for (Screenshot& s : screenshots) {
      if (s.taken || elapsed < s.shot.time) continue;
      pixels.resize(3 * static_cast<size_t>(width) * height);
      mjr_readPixels(pixels.data(), nullptr, input.state.rect[0], &context);
      s.taken = true;
      if (WritePpm(s.shot.path, pixels, width, height)) {
        std::printf("%s: screenshot %s at %.2f s\n", name, s.shot.path.c_str(), elapsed);
      } else {
        std::fprintf(stderr, "%s: error: cannot write the screenshot '%s'\n", name, s.shot.path.c_str());
      }
      std::fflush(stdout);
    }
    glfwSwapBuffers(window);
    if (frames++ == 0 && options.on_open) options.on_open();
    if (print_layout && panel.built() && !layout_printed) {
      layout_printed = true;
      for (const auto& [name, r] : panel.Layout(input.state, height)) {
        std::printf("layout: %s %d %d %d %d\n", name.c_str(), r.left, r.bottom, r.width, r.height);
      }
      std::fflush(stdout);
    }
    next_frame += frame_period;
    const double wait_s = std::chrono::duration<double>(next_frame - Clock::now()).count();
    if (wait_s > 0) {
      glfwWaitEventsTimeout(wait_s);
    } else {
      glfwPollEvents();
      next_frame = Clock::now();
    }
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  if (closed_by_user) *closed_by_user = glfwWindowShouldClose(window);
  std::printf("%s: %ld frames in %.2f s (%.1f a second, cap %g); received %ld states, %ld statuses, %ld "
              "policies, %ld true states\n", name, frames, elapsed, frames / std::max(elapsed, 1e-9), fps, live.states,
              live.statuses, live.policies, live.truths);
  if (truth_pairs > 0) {
    std::printf("%s: the estimate against the true state, at %ld frames where both were of one time: root off by "
                "up to %.1f cm and %.3f m/s\n", name, truth_pairs, 100 * truth_position_max, truth_velocity_max);
  }
  for (const Screenshot& s : screenshots) {
    if (!s.taken) std::fprintf(stderr, "%s: error: the window closed before the screenshot at %g s\n", name, s.shot.time);
  }
  mjr_freeContext(&scaled_context);
  mjr_freeContext(&context);
  mjv_freeScene(&scene);
  glfwDestroyWindow(window);
  for (const Screenshot& s : screenshots) {
    if (!s.taken) return 1;
  }
  return 0;
}

}  // namespace hmpc
