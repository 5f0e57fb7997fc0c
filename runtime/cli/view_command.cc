// `hmpc view`: the seed's operator interface over LCM. A window (GLFW, MuJoCo's renderer and mjui) that shows the
// robot from its state messages with the newest policy's plan, the planner's status and a live plot of its
// timing, and sends the operator's commands (cost switches, weights, parameters, pause and resume) as `hmpc op`
// does. A separate process: it never blocks the system it watches.
#include <GLFW/glfw3.h>
#include <sched.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "runtime/cli/behavior_selection.h"
#include "runtime/cli/commands.h"
#include "runtime/cli/scenario_catalog.h"
#include "runtime/cli/usage_error.h"
#include "runtime/model/model_search_path.h"
#include "runtime/model/robot_models.h"
#include "runtime/system/lcm_process.h"
#include "runtime/system/lcm_transport.h"
#include "runtime/view/live_feed.h"
#include "runtime/view/operator_panel.h"
#include "runtime/view/plan_overlay.h"
#include "runtime/view/robot_renderer.h"
#include "runtime/view/video.h"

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

struct Screenshot {
  std::string path;
  double time = 0;
  bool taken = false;
};

// Writes the window's pixels (bottom-up RGB from OpenGL) as a binary PPM, rows top to bottom.
bool WritePpm(const std::string& path, const std::vector<uint8_t>& rgb, int width, int height) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  std::fprintf(f, "P6\n%d %d\n255\n", width, height);
  for (int y = height - 1; y >= 0; y--) std::fwrite(rgb.data() + 3 * static_cast<size_t>(width) * y, 1, 3 * width, f);
  return std::fclose(f) == 0;
}

}  // namespace

int ViewCommand(const std::vector<std::string>& args) {
  ArgumentCursor cursor(args, "view");
  std::string url, model_file;
  RenderOptions size;
  size.width = 960;
  size.height = 540;
  double fps = 30, seconds = 0, wait = 30;
  bool print_layout = false;
  std::string priority = "idle";
  std::vector<Screenshot> screenshots;
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (a == "--url") {
      url = cursor.Value(a);
    } else if (a == "--size") {
      std::string why;
      if (!ParseVideoSize(cursor.Value(a), &size, &why)) throw UsageError("view: --size " + why);
    } else if (a == "--fps") {
      fps = cursor.Number(a, 1, 240);
    } else if (a == "--seconds") {
      seconds = cursor.Number(a, 0.1, 1e6);
    } else if (a == "--wait") {
      wait = cursor.Number(a, 0.1, 3600);
    } else if (a == "--model") {
      model_file = cursor.Value(a);
    } else if (a == "--screenshot") {
      // FILE.ppm@SECONDS: the window's pixels once the view has run that long.
      const std::string v = cursor.Value(a);
      const size_t at = v.rfind('@');
      char* end = nullptr;
      const double t = at == std::string::npos ? -1 : std::strtod(v.c_str() + at + 1, &end);
      if (at == std::string::npos || at == 0 || !end || *end != '\0' || !(t >= 0)) {
        throw UsageError("view: --screenshot expects FILE.ppm@SECONDS, got '" + v + "'");
      }
      screenshots.push_back({v.substr(0, at), t, false});
    } else if (a == "--print-layout") {
      print_layout = true;
    } else if (a == "--priority") {
      priority = cursor.Value(a);
      if (priority != "idle" && priority != "low" && priority != "normal") {
        throw UsageError("view: --priority expects idle, low or normal, got '" + priority + "'");
      }
    } else {
      cursor.Unknown(a, {"--url", "--size", "--fps", "--seconds", "--wait", "--model", "--screenshot", "--print-layout", "--priority"});
    }
  }

  // The view yields to the system it watches (set before any thread starts, so that LCM's and the software
  // renderer's threads inherit it): at SCHED_IDLE it takes only the CPU the robot and the planner leave; at
  // nice 19 ("low") it draws more frames and takes more from them (BENCHMARKS.md).
  if (priority == "idle") {
    sched_param param{};
    sched_setscheduler(0, SCHED_IDLE, &param);
  } else if (priority == "low") {
    setpriority(PRIO_PROCESS, 0, 19);
  }
  // The display first: without one there is nothing to do, and it says so in one line.
  glfwSetErrorCallback(OnGlfwError);
  if (!glfwInit()) {
    std::fprintf(stderr, "hmpc view: no display (%s); run it where there is one, or under Xvfb (xvfb-run hmpc view)\n",
                 g_glfw_error.c_str());
    return 1;
  }
  std::string error;
  std::unique_ptr<LiveFeed> feed = LiveFeed::Open(url, &error);
  if (!feed) {
    std::fprintf(stderr, "hmpc view: error: %s\n", error.c_str());
    glfwTerminate();
    return 1;
  }
  // The planner's status names the scenario, hence the behavior (the weights' ranges, the parameters) and the
  // robot model.
  std::printf("hmpc view: waiting for the planner's status on %s\n", ResolveLcmUrl(url).c_str());
  std::fflush(stdout);
  LiveSnapshot live;
  const StopToken stop;
  const auto wait_end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wait));
  while (live.statuses == 0 && Clock::now() < wait_end && !stop.stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    feed->Read(&live, false);
  }
  if (live.statuses == 0) {
    std::fprintf(stderr, "hmpc view: no status from the planner in %g s (is hmpc plan running, on the same URL?)\n", wait);
    glfwTerminate();
    return 1;
  }
  const BehaviorLibrary* library = nullptr;
  SelectedBehaviors behaviors;
  std::string robot_model = model_file;
  if (const std::optional<Scenario> scenario = FindScenario(live.status.scenario.empty() ? "stand" : live.status.scenario,
                                                            &error)) {
    behaviors = SelectBehaviors(scenario->behavior, "", &error);
    library = behaviors.library;
  }
  if (robot_model.empty()) {
    if (!library) {
      std::fprintf(stderr, "hmpc view: error: the planner runs scenario '%s', which this hmpc does not know; name the "
                   "robot with --model FILE\n", live.status.scenario.c_str());
      glfwTerminate();
      return 1;
    }
    robot_model = library->robot_model;
  }
  std::string model_path;
  if (!ResolveModelPath(robot_model, &model_path, &error)) {
    std::fprintf(stderr, "hmpc view: error: %s\n", error.c_str());
    glfwTerminate();
    return 1;
  }
  const UniqueModel model = LoadSimulationModel(model_path, SimulationModelOptions(), &error);
  if (!model) {
    std::fprintf(stderr, "hmpc view: error: %s\n", error.c_str());
    glfwTerminate();
    return 1;
  }
  PrepareRenderModel(model.get());  // the view's own copy: it only renders

  glfwWindowHint(GLFW_SAMPLES, 0);
  GLFWwindow* window = glfwCreateWindow(size.width, size.height, "hmpc view", nullptr, nullptr);
  if (!window) {
    std::fprintf(stderr, "hmpc view: no window (%s)\n", g_glfw_error.c_str());
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(0);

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
    const int64_t id = feed->Send(c);
    unanswered.push_back(id);
    std::printf("hmpc view: sent %s (id %lld)\n", Describe(c).c_str(), static_cast<long long>(id));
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
  while (!glfwWindowShouldClose(window) && !stop.stop_requested()) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    if (seconds > 0 && elapsed >= seconds) break;
    const long policies_before = live.policies;
    feed->Read(&live, true);
    if (live.policies != policies_before) plan.SetPolicy(live.policy);
    if (live.statuses != last_status_seen) {
      last_status_seen = live.statuses;
      iteration_history.push_back(live.status.iteration_ms);
      lag_history.push_back(live.status.policy_lag_ms);
      const auto answered = std::find(unanswered.begin(), unanswered.end(), live.status.command_id);
      if (answered != unanswered.end()) {
        operator_line = std::string(live.status.command_accepted ? "accepted: " : "REFUSED: ") + live.status.command_message;
        std::printf("hmpc view: %s\n", operator_line.c_str());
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
    if (live.states > 0 && live.state.nq == model->nq) {
      mju_copy(data->qpos, live.state.qpos.data(), model->nq);
      data->time = live.state.time;
    }
    mj_forward(model.get(), data.get());
    mju_copy3(camera.lookat, data->subtree_com + 3 * root);
    const mjrRect view = input.state.rect[2];
    mjv_updateScene(model.get(), data.get(), &option, nullptr, &camera, mjCAT_ALL, &scene);
    plan.AddTo(option, &scene);
    if (library && live.status.spec_hash == library->content_hash) {
      AddParameterTargets(*library, live.status.parameters, &scene);
    }
    mjr_render(view, &scene, &context);
    char labels[512], values[768];
    std::snprintf(labels, sizeof(labels),
                  "time\ncost\nplanner\niteration\npolicy lag\nregularization\nstep\nswitches\nlast switch\noperator");
    std::snprintf(values, sizeof(values), "%.2f s\n%s\n%s, %d threads\n%.1f ms\n%.1f ms\n%.3g\n%.2f\n%d\n%s\n%s",
                  data->time, live.status.active_cost.c_str(), live.status.paused ? "PAUSED" : "planning",
                  live.status.threads, live.status.iteration_ms, live.status.policy_lag_ms,
                  live.status.regularization, live.status.step, live.status.switch_count,
                  live.status.last_switch.empty() ? "-" : live.status.last_switch.c_str(),
                  operator_line.empty() ? "-" : operator_line.c_str());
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
      if (s.taken || elapsed < s.time) continue;
      pixels.resize(3 * static_cast<size_t>(width) * height);
      mjr_readPixels(pixels.data(), nullptr, input.state.rect[0], &context);
      s.taken = true;
      if (WritePpm(s.path, pixels, width, height)) {
        std::printf("hmpc view: screenshot %s at %.2f s\n", s.path.c_str(), elapsed);
      } else {
        std::fprintf(stderr, "hmpc view: error: cannot write the screenshot '%s'\n", s.path.c_str());
      }
      std::fflush(stdout);
    }
    glfwSwapBuffers(window);
    frames++;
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
  std::printf("hmpc view: %ld frames in %.2f s (%.1f a second, cap %g); received %ld states, %ld statuses, %ld "
              "policies\n", frames, elapsed, frames / std::max(elapsed, 1e-9), fps, live.states, live.statuses,
              live.policies);
  for (const Screenshot& s : screenshots) {
    if (!s.taken) std::fprintf(stderr, "hmpc view: error: the view ended before the screenshot at %g s\n", s.time);
  }
  mjr_freeContext(&context);
  mjv_freeScene(&scene);
  glfwDestroyWindow(window);
  glfwTerminate();
  for (const Screenshot& s : screenshots) {
    if (!s.taken) return 1;
  }
  return 0;
}

}  // namespace hmpc
