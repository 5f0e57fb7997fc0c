// Decoding any LCM message by its run-time schema (LcmSchema), with every read bounds-checked: a message that
// does not decode to exactly its bytes is undecodable, never a crash.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/spy/lcm_schema.h"

namespace hmpc {

/// One decoded member: a path ("qpos", "pose.position"), and its values as text (numbers shortest round-trip,
/// strings quoted); `array` when the member has dimensions (values then flattened row-major).
struct DecodedField {
  std::string path;
  std::string type;
  bool array = false;
  std::vector<std::string> values;
};

struct DecodedMessage {
  const LcmStruct* type = nullptr;
  std::vector<DecodedField> fields;
};

/// Decodes `data` (fingerprint first, as LCM publishes). False and why when the fingerprint is unknown, a read
/// would pass the end, an array size is negative or absurd, or bytes are left over. With `values` false only the
/// check is made and the fields stay empty (formatting a policy's 20 000 numbers costs far more than reading them).
bool DecodeMessage(const LcmSchema& schema, const uint8_t* data, size_t size, DecodedMessage* out, std::string* why,
                   bool values = true);

/// The message as text, one field a line ("qpos[28] = [0, 0, 1.28, ...]"); arrays shortened to `max_values`.
std::string FormatMessageText(const DecodedMessage& message, size_t max_values = 8);
/// The message as one JSON object of its fields (arrays whole).
std::string FormatMessageJson(const DecodedMessage& message);

}  // namespace hmpc
