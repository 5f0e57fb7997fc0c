// LCM type definitions read from .lcm files at run time, with lcm-gen's fingerprints, so the monitor can decode
// any message whose definition it is given without generated code.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace hmpc {

struct LcmDimension {
  bool constant = true;  ///< a number (true) or the name of an earlier integer member (false)
  std::string size;      ///< as written
};

struct LcmMember {
  std::string type;  ///< a primitive (int8_t ... double, string, boolean, byte) or a struct, package-qualified
  std::string name;
  std::vector<LcmDimension> dimensions;
};

struct LcmStruct {
  std::string package;
  std::string name;       ///< without the package
  std::vector<LcmMember> members;
  uint64_t base_hash = 0; ///< lcm-gen's struct hash (before nested types and the final rotation)
  std::string full_name() const { return package.empty() ? name : package + "." + name; }
};

/// Every struct read so far, by full name; fingerprints as lcm-gen's getHash() computes them.
class LcmSchema {
 public:
  /// Parses the text of one .lcm file (`file` names it in errors). False, and why with the line, on a syntax error.
  bool Parse(const std::string& file, const std::string& text, std::string* error);
  /// Reads every .lcm file in `path` (a file or a directory). False and why on failure.
  bool Load(const std::string& path, std::string* error);

  /// lcm-gen's fingerprint (getHash()) of `full_name`; 0 when unknown or a nested type is missing.
  int64_t Fingerprint(const std::string& full_name) const;
  /// The struct whose fingerprint is `fingerprint`, or null (structs with identical fields share one).
  const LcmStruct* FindByFingerprint(int64_t fingerprint) const;
  const LcmStruct* Find(const std::string& full_name) const;
  const std::map<std::string, LcmStruct>& structs() const { return structs_; }

 private:
  uint64_t ComputeHash(const LcmStruct& s, std::vector<std::string>* parents) const;
  std::map<std::string, LcmStruct> structs_;
};

bool IsLcmPrimitive(const std::string& type);

}  // namespace hmpc
