#include "runtime/cli/video_flags.h"

namespace hmpc {

bool ParseVideoFlag(const std::string& flag, ArgumentCursor& cursor, VideoOptions* options) {
  if (flag == "--video") {
    options->path = cursor.Value(flag);
  } else if (flag == "--video-size") {
    std::string why;
    if (!ParseVideoSize(cursor.Value(flag), &options->render, &why)) {
      throw UsageError(cursor.command() + ": --video-size " + why);
    }
  } else if (flag == "--video-camera") {
    options->render.camera = cursor.Value(flag);
  } else {
    return false;
  }
  return true;
}

std::vector<std::string> VideoFlags() { return {"--video", "--video-size", "--video-camera"}; }

}  // namespace hmpc
