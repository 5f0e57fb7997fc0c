#include "runtime/view/robot_renderer.h"

#include <algorithm>
#include <cstring>

namespace hmpc {
namespace {

// The root body: the body of the first free joint (the humanoid's torso), else the first body after the world.
int RootBody(const mjModel* m) {
  for (int j = 0; j < m->njnt; j++) {
    if (m->jnt_type[j] == mjJNT_FREE) return m->jnt_bodyid[j];
  }
  return m->nbody > 1 ? 1 : 0;
}

// A large thin box with the plane's material looks the same as an infinite plane from the robot.
void PlanesAsBoxes(mjModel* m) {
  const mjtNum half_size = std::max<mjtNum>(m->vis.map.zfar * m->stat.extent, 50);
  const mjtNum half_thickness = 0.01;
  for (int g = 0; g < m->ngeom; g++) {
    if (m->geom_type[g] != mjGEOM_PLANE) continue;
    mjtNum* size = m->geom_size + 3 * g;
    if (size[0] <= 0) size[0] = half_size;
    if (size[1] <= 0) size[1] = half_size;
    size[2] = half_thickness;
    m->geom_type[g] = mjGEOM_BOX;
    // The box's top face is the plane: move it down along the plane's normal (its local z axis).
    mjtNum normal[3], local_z[3] = {0, 0, 1};
    mju_rotVecQuat(normal, local_z, m->geom_quat + 4 * g);
    for (int k = 0; k < 3; k++) m->geom_pos[3 * g + k] -= half_thickness * normal[k];
  }
}

}  // namespace

void PrepareRenderModel(mjModel* m) {
  m->vis.quality.offsamples = 0;
  m->vis.quality.shadowsize = 0;
  m->vis.quality.numslices = 16;  // MuJoCo's default 28: at these sizes the difference does not show
  m->vis.quality.numstacks = 8;
  PlanesAsBoxes(m);
}

std::vector<std::string> CameraChoices(const mjModel* model) {
  std::vector<std::string> choices = {"track"};
  for (int c = 0; c < model->ncam; c++) choices.push_back(mj_id2name(model, mjOBJ_CAMERA, c));
  return choices;
}

std::unique_ptr<RobotRenderer> RobotRenderer::Create(const mjModel* model, const RenderOptions& options,
                                                     std::string* error) {
  if (options.width < 16 || options.width > 4096 || options.height < 16 || options.height > 4096) {
    *error = "the image size " + std::to_string(options.width) + "x" + std::to_string(options.height) +
             " is out of [16, 4096] pixels a side";
    return nullptr;
  }
  int camera_id = -1;
  if (options.camera != "track") {
    camera_id = mj_name2id(model, mjOBJ_CAMERA, options.camera.c_str());
    if (camera_id < 0) {
      std::string valid;
      for (const std::string& c : CameraChoices(model)) valid += (valid.empty() ? "" : ", ") + c;
      *error = "the model has no camera '" + options.camera + "' (valid: " + valid + ")";
      return nullptr;
    }
  }
  std::unique_ptr<RobotRenderer> r(new RobotRenderer());
  r->width_ = options.width;
  r->height_ = options.height;
  r->render_model_ = CopyModel(model);
  mjModel* m = r->render_model_.get();
  m->vis.global.offwidth = options.width;
  m->vis.global.offheight = options.height;
  PrepareRenderModel(m);
  r->data_.reset(mj_makeData(m));

  mjv_defaultScene(&r->scene_);
  mjv_defaultCamera(&r->camera_);
  mjv_defaultOption(&r->option_);
  mjr_defaultContext(&r->context_);
  mjv_makeScene(m, &r->scene_, 2000);
  r->scene_made_ = true;
  mjr_makeContext(m, &r->context_, mjFONTSCALE_150);
  r->context_made_ = true;
  if (!r->context_.offFBO || r->context_.offWidth < options.width || r->context_.offHeight < options.height) {
    *error = "MuJoCo could not make its offscreen framebuffer of " + std::to_string(options.width) + "x" +
             std::to_string(options.height) + " pixels in this OpenGL context";
    return nullptr;
  }
  mjr_setBuffer(mjFB_OFFSCREEN, &r->context_);
  r->scene_.flags[mjRND_SHADOW] = 0;
  r->scene_.flags[mjRND_REFLECTION] = 0;
  r->scene_.flags[mjRND_SKYBOX] = 0;
  if (camera_id >= 0) {
    r->camera_.type = mjCAMERA_FIXED;
    r->camera_.fixedcamid = camera_id;
  } else {
    // From the robot's front left, a little above its head: the feet, the hands and the torso in view. MuJoCo's
    // tracking camera eases toward the body from frame to frame; this one looks at the root body's centre of
    // mass in every frame, so that a frame depends on its state alone.
    r->camera_.type = mjCAMERA_FREE;
    r->track_body_ = RootBody(m);
    r->camera_.distance = 3.5;
    r->camera_.azimuth = 150;
    r->camera_.elevation = -15;
  }
  r->flipped_.resize(3 * static_cast<size_t>(options.width) * options.height);
  r->pixels_.resize(r->flipped_.size());
  return r;
}

RobotRenderer::~RobotRenderer() {
  if (context_made_) mjr_freeContext(&context_);
  if (scene_made_) mjv_freeScene(&scene_);
}

const std::vector<uint8_t>& RobotRenderer::Render(double time, const double* qpos, const std::string& overlay) {
  const mjModel* m = render_model_.get();
  mjData* d = data_.get();
  d->time = time;
  mju_copy(d->qpos, qpos, m->nq);
  mju_zero(d->qvel, m->nv);
  mj_forward(m, d);
  if (track_body_ >= 0) mju_copy3(camera_.lookat, d->subtree_com + 3 * track_body_);
  mjv_updateScene(m, d, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_render(viewport, &scene_, &context_);
  if (!overlay.empty()) {
    std::string labels, values;
    size_t start = 0;
    while (start <= overlay.size()) {
      size_t end = overlay.find('\n', start);
      if (end == std::string::npos) end = overlay.size();
      const std::string line = overlay.substr(start, end - start);
      const size_t tab = line.find('\t');
      labels += (labels.empty() ? "" : "\n") + line.substr(0, tab);
      values += (values.empty() ? "" : "\n") + (tab == std::string::npos ? "" : line.substr(tab + 1));
      start = end + 1;
    }
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, labels.c_str(), values.c_str(), &context_);
  }
  mjr_readPixels(flipped_.data(), nullptr, viewport, &context_);
  // OpenGL's rows run bottom to top.
  const size_t row = 3 * static_cast<size_t>(width_);
  for (int y = 0; y < height_; y++) {
    std::memcpy(pixels_.data() + row * y, flipped_.data() + row * (height_ - 1 - y), row);
  }
  return pixels_;
}

}  // namespace hmpc
