// The video flags, one parser for the commands that film (`hmpc run`, `hmpc replay`): --video FILE,
// --video-size WxH, --video-camera track|NAME.
#pragma once

#include <string>
#include <vector>

#include "runtime/cli/usage_error.h"
#include "runtime/view/video.h"

namespace hmpc {

/// When `flag` is one of VideoFlags(), reads its value from `cursor` into `options` and returns true; otherwise
/// returns false and consumes nothing. A malformed size is a UsageError naming the flag.
bool ParseVideoFlag(const std::string& flag, ArgumentCursor& cursor, VideoOptions* options);

/// The flags ParseVideoFlag reads, for the list of valid flags.
std::vector<std::string> VideoFlags();

}  // namespace hmpc
