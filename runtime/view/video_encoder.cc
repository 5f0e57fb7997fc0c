#include "runtime/view/video_encoder.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>

extern char** environ;

namespace hmpc {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

bool VideoEncoder::Available(std::string* error) {
  const char* path = std::getenv("PATH");
  std::string rest = path ? path : "";
  while (true) {
    const size_t colon = rest.find(':');
    const std::string folder = rest.substr(0, colon);
    if (access(((folder.empty() ? "." : folder) + "/ffmpeg").c_str(), X_OK) == 0) return true;
    if (colon == std::string::npos) break;
    rest = rest.substr(colon + 1);
  }
  *error = "no ffmpeg on the PATH; videos need Debian's ffmpeg package";
  return false;
}

const std::vector<std::string>& VideoEncoder::Extensions() {
  static const std::vector<std::string> extensions = {".mp4", ".mkv", ".mov"};
  return extensions;
}

bool VideoEncoder::CheckPath(const std::string& path, std::string* error) {
  bool known = false;
  std::string valid;
  for (const std::string& e : Extensions()) {
    known = known || EndsWith(path, e);
    valid += (valid.empty() ? "" : ", ") + e;
  }
  if (!known) *error = "the video '" + path + "' needs one of the extensions " + valid;
  return known;
}

std::unique_ptr<VideoEncoder> VideoEncoder::Open(const std::string& path, int width, int height, double fps,
                                                 std::string* error) {
  if (!CheckPath(path, error)) return nullptr;
  if (width % 2 != 0 || height % 2 != 0) {
    *error = "the video size " + std::to_string(width) + "x" + std::to_string(height) +
             " must be even on both sides (H.264)";
    return nullptr;
  }
  // A write to a pipe whose reader died must fail with EPIPE, not end this process.
  std::signal(SIGPIPE, SIG_IGN);
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {  // dup2 clears the flag on ffmpeg's stdin
    *error = std::string("cannot make a pipe to ffmpeg: ") + std::strerror(errno);
    return nullptr;
  }
  // A pipe that holds a whole frame or more lets the next frame render while ffmpeg encodes this one (Linux's
  // default holds 64 KiB, a tenth of a 640x360 frame). The request may be refused; it only costs speed then.
  fcntl(fds[1], F_SETPIPE_SZ, 1 << 20);
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const std::string rate = std::to_string(fps);
  const char* argv[] = {"ffmpeg", "-nostdin", "-hide_banner", "-loglevel", "error", "-y",
                        "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", size.c_str(), "-r", rate.c_str(), "-i", "pipe:0",
                        "-an", "-c:v", "libx264", "-preset", "ultrafast", "-pix_fmt", "yuv420p",
                        "-movflags", "+faststart", path.c_str(), nullptr};
  // x264's fastest preset: two thirds of the CPU time of "veryfast", for files four times larger (about 0.5 MB
  // for 10 s at 640x360); the frames are rendered on the same two cores, and the files stay small.
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  pid_t pid = -1;
  const int spawned = posix_spawnp(&pid, "ffmpeg", &actions, nullptr, const_cast<char* const*>(argv), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[0]);
  if (spawned != 0) {
    close(fds[1]);
    *error = std::string("cannot start ffmpeg (") + std::strerror(spawned) +
             "); videos need Debian's ffmpeg package";
    return nullptr;
  }
  std::unique_ptr<VideoEncoder> encoder(new VideoEncoder());
  encoder->pipe_ = fds[1];
  encoder->ffmpeg_ = pid;
  encoder->frame_bytes_ = 3 * static_cast<size_t>(width) * height;
  encoder->path_ = path;
  return encoder;
}

bool VideoEncoder::Write(const std::vector<uint8_t>& rgb, std::string* error) {
  if (rgb.size() != frame_bytes_) {
    *error = "a frame of " + std::to_string(rgb.size()) + " bytes for a video of " + std::to_string(frame_bytes_);
    return false;
  }
  size_t written = 0;
  while (written < rgb.size()) {
    const ssize_t n = write(pipe_, rgb.data() + written, rgb.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      *error = "ffmpeg stopped taking frames for '" + path_ + "' (" + std::strerror(errno) + ")";
      return false;
    }
    written += static_cast<size_t>(n);
  }
  return true;
}

bool VideoEncoder::Finish(std::string* error) {
  if (pipe_ >= 0) close(pipe_);
  pipe_ = -1;
  if (ffmpeg_ < 0) return true;
  int status = 0;
  while (waitpid(ffmpeg_, &status, 0) < 0 && errno == EINTR) {
  }
  ffmpeg_ = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    *error = "ffmpeg failed to write '" + path_ + "' (exit status " +
             std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")";
    return false;
  }
  return true;
}

VideoEncoder::~VideoEncoder() {
  std::string ignored;
  Finish(&ignored);
}

}  // namespace hmpc
