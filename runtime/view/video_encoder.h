// Encodes RGB frames into a video file with Debian's ffmpeg, fed raw frames through a pipe (H.264 in MP4,
// Matroska or QuickTime, chosen by the file's extension).
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace hmpc {

class VideoEncoder {
 public:
  /// Whether ffmpeg is on the PATH (so that a run can refuse a video before it starts); false and what to install.
  static bool Available(std::string* error);
  /// The file extensions Open accepts.
  static const std::vector<std::string>& Extensions();
  /// Whether `path` ends in one of Extensions(); false and the message listing them.
  static bool CheckPath(const std::string& path, std::string* error);
  /// Starts ffmpeg writing `path`; null and why when the extension is not one of Extensions() (they are
  /// listed), the size is odd (H.264's colour planes need even sides) or ffmpeg cannot be started.
  static std::unique_ptr<VideoEncoder> Open(const std::string& path, int width, int height, double fps,
                                            std::string* error);
  ~VideoEncoder();  ///< ends ffmpeg if Finish was not called (the file is then incomplete)
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  /// Writes one frame of width x height RGB pixels, rows top to bottom; false and why when ffmpeg stopped.
  bool Write(const std::vector<uint8_t>& rgb, std::string* error);
  /// Closes the pipe and waits for ffmpeg; false and why when it failed (its own message is on stderr).
  bool Finish(std::string* error);

 private:
  VideoEncoder() = default;
  int pipe_ = -1;
  pid_t ffmpeg_ = -1;
  size_t frame_bytes_ = 0;
  std::string path_;
};

}  // namespace hmpc
