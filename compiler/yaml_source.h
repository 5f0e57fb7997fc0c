// Loading a YAML file safely (size, encoding, depth) and reading its mappings strictly, with the place of every
// node kept for error messages.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "compiler/diagnostics.h"

namespace hmpc {
namespace compiler {

/// Behavior files larger than this are refused before parsing.
constexpr size_t kMaxSpecBytes = 4 << 20;

/// A parsed YAML file and its text (kept to find where quoted scalars start).
struct YamlSource {
  std::string file;
  std::string text;
  YAML::Node root;

  /// The place of `node` (its first character).
  SourceLocation Where(const YAML::Node& node) const;
  /// The place of character `offset` of the scalar `node` (skipping its opening quote, if any).
  SourceLocation WhereInScalar(const YAML::Node& node, int offset) const;
};

/// Reads and parses `path`. Refuses, with an error in `diagnostics`, a missing, empty, oversized, binary or
/// non-UTF-8 file, invalid or too deeply nested YAML, and a document that is not a mapping.
bool LoadYamlSource(const std::string& path, Diagnostics* diagnostics, YamlSource* source);

/// The same, from text already in memory (`file` names it in messages).
bool ParseYamlSource(const std::string& file, std::string text, Diagnostics* diagnostics, YamlSource* source);

/// Strict reading of one mapping: every key must be asked for (Required or Optional) before Finish, which
/// reports the keys that were not, and duplicates, with the allowed keys.
class MappingReader {
 public:
  /// `what` names the mapping in messages ("term 'stand_height'").
  MappingReader(const YamlSource& source, const YAML::Node& node, std::string what, Diagnostics* diagnostics);

  /// False (after an error) when the node is not a mapping.
  bool ok() const { return ok_; }
  /// The value of `key`; an error when it is missing. Null node when missing.
  YAML::Node Required(const std::string& key);
  /// The value of `key`, or a null node (IsDefined() false) when missing.
  YAML::Node Optional(const std::string& key);
  /// Reports unknown and duplicate keys.
  void Finish();

 private:
  const YamlSource& source_;
  YAML::Node node_;
  std::string what_;
  Diagnostics* diagnostics_;
  std::vector<std::string> allowed_;
  bool ok_ = false;
};

/// Scalar readers: false, after an error naming `what` and the expected type, when `node` does not hold one.
bool ReadString(const YamlSource& source, const YAML::Node& node, const std::string& what, Diagnostics* d,
                std::string* value);
bool ReadNumber(const YamlSource& source, const YAML::Node& node, const std::string& what, Diagnostics* d,
                double* value);
bool ReadBool(const YamlSource& source, const YAML::Node& node, const std::string& what, Diagnostics* d,
              bool* value);
/// A number or a sequence of numbers.
bool ReadNumbers(const YamlSource& source, const YAML::Node& node, const std::string& what, Diagnostics* d,
                 std::vector<double>* values);

/// The name of the file at `path` without its folder and extensions: what a scenario or robot description is
/// called.
std::string FileStem(const std::string& path);

/// "a mapping", "a sequence", "a scalar", "nothing".
std::string NodeKind(const YAML::Node& node);

}  // namespace compiler
}  // namespace hmpc
