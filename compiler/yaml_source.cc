#include "compiler/yaml_source.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace hmpc {
namespace compiler {

SourceLocation YamlSource::Where(const YAML::Node& node) const {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return {file, 0, 0};
  return {file, mark.line + 1, mark.column + 1};
}

SourceLocation YamlSource::WhereInScalar(const YAML::Node& node, int offset) const {
  SourceLocation where = Where(node);
  const YAML::Mark mark = node.Mark();
  if (!mark.is_null() && mark.pos >= 0 && static_cast<size_t>(mark.pos) < text.size()) {
    const char first = text[mark.pos];
    if (first == '"' || first == '\'') where.column += 1;
  }
  where.column += offset;
  return where;
}

namespace {

// Where the first byte that is not valid UTF-8 (or is NUL) lies, or -1.
long FirstInvalidByte(const std::string& text) {
  const size_t n = text.size();
  size_t i = 0;
  while (i < n) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == 0) return static_cast<long>(i);
    int extra = 0;
    if (c < 0x80) {
      extra = 0;
    } else if ((c & 0xE0) == 0xC0 && c >= 0xC2) {
      extra = 1;
    } else if ((c & 0xF0) == 0xE0) {
      extra = 2;
    } else if ((c & 0xF8) == 0xF0 && c <= 0xF4) {
      extra = 3;
    } else {
      return static_cast<long>(i);
    }
    for (int k = 1; k <= extra; k++) {
      if (i + k >= n || (static_cast<unsigned char>(text[i + k]) & 0xC0) != 0x80) return static_cast<long>(i);
    }
    i += extra + 1;
  }
  return -1;
}

SourceLocation LocationOfOffset(const std::string& file, const std::string& text, long offset) {
  int line = 1, column = 1;
  for (long i = 0; i < offset; i++) {
    if (text[i] == '\n') {
      line++;
      column = 1;
    } else {
      column++;
    }
  }
  return {file, line, column};
}

// A quoted scalar ('150', "true") is a string: yaml-cpp tags it "!", a plain one "?".
bool Quoted(const YAML::Node& node) { return node.Tag() == "!"; }

// The first tab in the leading whitespace of a line up to `last_line` (all lines when 0); line 0 when none.
SourceLocation FirstIndentingTab(const std::string& file, const std::string& text, int last_line) {
  int line = 1, column = 1;
  bool leading = true;
  for (const char c : text) {
    if (last_line > 0 && line > last_line) break;
    if (c == '\n') {
      line++;
      column = 1;
      leading = true;
      continue;
    }
    if (leading && c == '\t') return {file, line, column};
    if (c != ' ') leading = false;
    column++;
  }
  return {file, 0, 0};
}

// Where the failing line holds an unquoted value that starts with '[' and has a call in it, it was meant as an
// expression: YAML read a flow sequence.
std::string UnquotedExpressionHint(const std::string& text, int line) {
  if (line <= 0) return "";
  size_t begin = 0;
  for (int l = 1; l < line && begin != std::string::npos; l++) {
    begin = text.find('\n', begin);
    if (begin != std::string::npos) begin++;
  }
  if (begin == std::string::npos) return "";
  const std::string row = text.substr(begin, text.find('\n', begin) - begin);
  const size_t bracket = row.find(": [");
  if (bracket == std::string::npos || row.find('(', bracket) == std::string::npos) return "";
  return " (an expression is a string: quote one that starts with '[', e.g. residual: \"[a - b, c]\")";
}

}  // namespace

bool ParseYamlSource(const std::string& file, std::string text, Diagnostics* diagnostics, YamlSource* source) {
  source->file = file;
  if (text.size() > kMaxSpecBytes) {
    diagnostics->Error({file, 0, 0}, "file is " + std::to_string(text.size()) + " bytes; behavior files are limited to " +
                                         std::to_string(kMaxSpecBytes) + " bytes");
    return false;
  }
  const long bad = FirstInvalidByte(text);
  if (bad >= 0) {
    diagnostics->Error(LocationOfOffset(file, text, bad),
                       "not a text file: byte " + std::to_string(bad) + " is not valid UTF-8 (a behavior file is YAML text)");
    return false;
  }
  source->text = std::move(text);
  try {
    source->root = YAML::Load(source->text);
  } catch (const YAML::Exception& e) {
    const YAML::Mark mark = e.mark;
    const SourceLocation where = mark.is_null() ? SourceLocation{file, 0, 0}
                                                : SourceLocation{file, mark.line + 1, mark.column + 1};
    // yaml-cpp's messages name the parser's state; the two mistakes people make get their fix.
    const SourceLocation tab = FirstIndentingTab(file, source->text, where.line);
    if (tab.line > 0) {
      diagnostics->Error(tab, "invalid YAML: a tab in the indentation (YAML forbids tabs there: indent with spaces)");
    } else {
      diagnostics->Error(where, "invalid YAML: " + e.msg + UnquotedExpressionHint(source->text, where.line));
    }
    return false;
  }
  if (!source->root.IsDefined() || source->root.IsNull()) {
    diagnostics->Error({file, 1, 1}, "empty file: expected a mapping with 'robot', 'default_cost' and 'classes'");
    return false;
  }
  if (!source->root.IsMap()) {
    diagnostics->Error(source->Where(source->root),
                       "expected a mapping with 'robot', 'default_cost' and 'classes' at the top, found " +
                           NodeKind(source->root));
    return false;
  }
  return true;
}

bool LoadYamlSource(const std::string& path, Diagnostics* diagnostics, YamlSource* source) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    diagnostics->Error({path, 0, 0}, "cannot open file");
    return false;
  }
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) {
    diagnostics->Error({path, 0, 0}, "cannot read file (is it a directory?)");
    return false;
  }
  if (static_cast<size_t>(size) > kMaxSpecBytes) {
    diagnostics->Error({path, 0, 0}, "file is " + std::to_string(size) + " bytes; behavior files are limited to " +
                                         std::to_string(kMaxSpecBytes) + " bytes");
    return false;
  }
  in.seekg(0);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return ParseYamlSource(path, buffer.str(), diagnostics, source);
}

std::string NodeKind(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsMap()) return "a mapping";
  if (node.IsSequence()) return "a sequence";
  return "the scalar '" + node.Scalar() + "'";
}

MappingReader::MappingReader(const YamlSource& source, const YAML::Node& node, std::string what,
                             Diagnostics* diagnostics)
    : source_(source), node_(node), what_(std::move(what)), diagnostics_(diagnostics) {
  ok_ = node.IsMap();
  if (!ok_) diagnostics_->Error(source_.Where(node), what_ + ": expected a mapping, found " + NodeKind(node));
}

YAML::Node MappingReader::Optional(const std::string& key) {
  allowed_.push_back(key);
  if (!ok_) return YAML::Node(YAML::NodeType::Undefined);
  for (const auto& item : node_) {
    if (item.first.IsScalar() && item.first.Scalar() == key) return item.second;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

YAML::Node MappingReader::Required(const std::string& key) {
  YAML::Node value = Optional(key);
  if (ok_ && !value.IsDefined()) {
    diagnostics_->Error(source_.Where(node_), what_ + ": missing required key '" + key + "'");
  }
  return value;
}

void MappingReader::Finish() {
  if (!ok_) return;
  std::set<std::string> seen;
  for (const auto& item : node_) {
    if (!item.first.IsScalar()) {
      diagnostics_->Error(source_.Where(item.first), what_ + ": keys must be plain names, found " + NodeKind(item.first));
      continue;
    }
    const std::string& key = item.first.Scalar();
    bool known = false;
    for (const std::string& a : allowed_) known = known || a == key;
    if (!known) {
      diagnostics_->Error(source_.Where(item.first), what_ + ": unknown key '" + key + "'" + SuggestName(key, allowed_));
    }
    if (!seen.insert(key).second) diagnostics_->Error(source_.Where(item.first), what_ + ": key '" + key + "' appears twice");
  }
}

bool ReadString(const YamlSource& source, const YAML::Node& node, const std::string& what, Diagnostics* d,
                std::string* value) {
  if (!node.IsScalar()) {
    d->Error(source.Where(node), what + ": expected a string, found " + NodeKind(node));
    return false;
  }
  *value = node.Scalar();
  return true;
}

bool ReadNumber(const YamlSource& source, const YAML::Node& node, const std::string& what, Diagnostics* d,
                double* value) {
  if (!node.IsScalar()) {
    d->Error(source.Where(node), what + ": expected a number, found " + NodeKind(node));
    return false;
  }
  const std::string& text = node.Scalar();
  if (Quoted(node)) {
    d->Error(source.Where(node), what + ": expected a number, found the string '" + text + "' (remove the quotes)");
    return false;
  }
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) {
    d->Error(source.Where(node), what + ": expected a finite number, found '" + text + "'");
    return false;
  }
  *value = v;
  return true;
}

bool ReadBool(const YamlSource& source, const YAML::Node& node, const std::string& what, Diagnostics* d,
              bool* value) {
  if (node.IsScalar() && !Quoted(node) && (node.Scalar() == "true" || node.Scalar() == "false")) {
    *value = node.Scalar() == "true";
    return true;
  }
  d->Error(source.Where(node), what + ": expected true or false, found " +
                                   (node.IsScalar() && Quoted(node) ? "the string '" + node.Scalar() + "' (remove the quotes)"
                                                                    : NodeKind(node)));
  return false;
}

bool ReadNumbers(const YamlSource& source, const YAML::Node& node, const std::string& what, Diagnostics* d,
                 std::vector<double>* values) {
  values->clear();
  if (node.IsScalar()) {
    double v = 0;
    if (!ReadNumber(source, node, what, d, &v)) return false;
    values->push_back(v);
    return true;
  }
  if (!node.IsSequence() || node.size() == 0) {
    d->Error(source.Where(node), what + ": expected a number or a non-empty list of numbers, found " + NodeKind(node));
    return false;
  }
  bool ok = true;
  for (const YAML::Node& item : node) {
    double v = 0;
    ok = ReadNumber(source, item, what, d, &v) && ok;
    values->push_back(v);
  }
  return ok;
}

std::string FileStem(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = name.find('.');
  return dot == std::string::npos ? name : name.substr(0, dot);
}

}  // namespace compiler
}  // namespace hmpc
