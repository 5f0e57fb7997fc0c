#include "runtime/spy/lcm_schema.h"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

namespace hmpc {

bool IsLcmPrimitive(const std::string& type) {
  static const char* const kPrimitives[] = {"int8_t", "int16_t", "int32_t", "int64_t", "byte",
                                            "float",  "double",  "string",  "boolean"};
  for (const char* p : kPrimitives) {
    if (type == p) return true;
  }
  return false;
}

namespace {

// lcm-gen's hash (lcmgen.c): ((v << 8) ^ (v >> 55)) + c on an int64_t, so the right shift is arithmetic (it
// copies the sign bit); strings are prefixed by their length.
uint64_t HashUpdate(uint64_t v, char c) {
  const uint64_t shifted = static_cast<uint64_t>(static_cast<int64_t>(v) >> 55);
  return ((v << 8) ^ shifted) + static_cast<uint64_t>(static_cast<int64_t>(c));
}
uint64_t HashString(uint64_t v, const std::string& s) {
  v = HashUpdate(v, static_cast<char>(s.size()));
  for (char c : s) v = HashUpdate(v, c);
  return v;
}

struct Token {
  std::string text;
  int line;
};

// Splits .lcm text into tokens, dropping // and /* */ comments.
bool Tokenize(const std::string& text, std::vector<Token>* tokens, std::string* error) {
  int line = 1;
  size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      line++;
      i++;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      i++;
    } else if (c == '/' && i + 1 < text.size() && text[i + 1] == '/') {
      while (i < text.size() && text[i] != '\n') i++;
    } else if (c == '/' && i + 1 < text.size() && text[i + 1] == '*') {
      const size_t end = text.find("*/", i + 2);
      if (end == std::string::npos) {
        *error = "line " + std::to_string(line) + ": unterminated comment";
        return false;
      }
      line += static_cast<int>(std::count(text.begin() + i, text.begin() + end, '\n'));
      i = end + 2;
    } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-' || c == '+') {
      size_t j = i;
      while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_' || text[j] == '.' ||
                                 text[j] == '-' || text[j] == '+')) {
        j++;
      }
      tokens->push_back({text.substr(i, j - i), line});
      i = j;
    } else {
      tokens->push_back({std::string(1, c), line});
      i++;
    }
  }
  return true;
}

}  // namespace

bool LcmSchema::Parse(const std::string& file, const std::string& text, std::string* error) {
  std::vector<Token> t;
  if (!Tokenize(text, &t, error)) {
    *error = file + ": " + *error;
    return false;
  }
  size_t i = 0;
  std::string package;
  auto fail = [&](const std::string& what) {
    const int line = i < t.size() ? t[i].line : (t.empty() ? 1 : t.back().line);
    *error = file + ":" + std::to_string(line) + ": " + what;
    return false;
  };
  auto expect = [&](const std::string& s) {
    if (i >= t.size() || t[i].text != s) return false;
    i++;
    return true;
  };
  while (i < t.size()) {
    if (t[i].text == "package") {
      i++;
      if (i >= t.size()) return fail("expected a package name");
      package = t[i++].text;
      if (!expect(";")) return fail("expected ';' after the package name");
      continue;
    }
    if (t[i].text != "struct") return fail("expected 'package' or 'struct', found '" + t[i].text + "'");
    i++;
    if (i >= t.size()) return fail("expected a struct name");
    LcmStruct s;
    s.package = package;
    s.name = t[i++].text;
    if (!expect("{")) return fail("expected '{' after struct " + s.name);
    while (i < t.size() && t[i].text != "}") {
      if (t[i].text == "const") {  // constants do not enter the encoding or the hash
        while (i < t.size() && t[i].text != ";") i++;
        if (!expect(";")) return fail("expected ';' after a constant");
        continue;
      }
      LcmMember m;
      m.type = t[i++].text;
      if (!IsLcmPrimitive(m.type) && m.type.find('.') == std::string::npos && !package.empty()) {
        m.type = package + "." + m.type;
      }
      if (i >= t.size()) return fail("expected a member name");
      m.name = t[i++].text;
      while (expect("[")) {
        if (i >= t.size()) return fail("expected an array size");
        LcmDimension dim;
        dim.size = t[i++].text;
        dim.constant = std::isdigit(static_cast<unsigned char>(dim.size[0]));
        if (!expect("]")) return fail("expected ']'");
        m.dimensions.push_back(dim);
      }
      if (!expect(";")) return fail("expected ';' after member " + m.name);
      s.members.push_back(m);
    }
    if (!expect("}")) return fail("expected '}' to close struct " + s.name);
    uint64_t v = 0x12345678;
    for (const LcmMember& m : s.members) {
      v = HashString(v, m.name);
      if (IsLcmPrimitive(m.type)) v = HashString(v, m.type);
      v = HashUpdate(v, static_cast<char>(m.dimensions.size()));
      for (const LcmDimension& d : m.dimensions) {
        v = HashUpdate(v, d.constant ? 0 : 1);  // LCM_CONST = 0, LCM_VAR = 1
        v = HashString(v, d.size);
      }
    }
    s.base_hash = v;
    structs_[s.full_name()] = s;
  }
  return true;
}

bool LcmSchema::Load(const std::string& path, std::string* error) {
  struct stat info;
  if (stat(path.c_str(), &info) != 0) {
    *error = "cannot read '" + path + "'";
    return false;
  }
  std::vector<std::string> files;
  if (S_ISDIR(info.st_mode)) {
    DIR* dir = opendir(path.c_str());
    if (!dir) {
      *error = "cannot list '" + path + "'";
      return false;
    }
    while (const dirent* e = readdir(dir)) {
      const std::string name = e->d_name;
      if (name.size() > 4 && name.compare(name.size() - 4, 4, ".lcm") == 0) files.push_back(path + "/" + name);
    }
    closedir(dir);
    std::sort(files.begin(), files.end());
  } else {
    files.push_back(path);
  }
  for (const std::string& f : files) {
    std::ifstream in(f);
    std::stringstream text;
    text << in.rdbuf();
    if (!Parse(f, text.str(), error)) return false;
  }
  return true;
}

uint64_t LcmSchema::ComputeHash(const LcmStruct& s, std::vector<std::string>* parents) const {
  for (const std::string& p : *parents) {
    if (p == s.full_name()) return 0;
  }
  parents->push_back(s.full_name());
  uint64_t hash = s.base_hash;
  for (const LcmMember& m : s.members) {
    if (IsLcmPrimitive(m.type)) continue;
    const auto nested = structs_.find(m.type);
    if (nested == structs_.end()) {
      parents->pop_back();
      return 0;
    }
    hash += ComputeHash(nested->second, parents);
  }
  parents->pop_back();
  return (hash << 1) + ((hash >> 63) & 1);
}

int64_t LcmSchema::Fingerprint(const std::string& full_name) const {
  const auto s = structs_.find(full_name);
  if (s == structs_.end()) return 0;
  std::vector<std::string> parents;
  return static_cast<int64_t>(ComputeHash(s->second, &parents));
}

const LcmStruct* LcmSchema::FindByFingerprint(int64_t fingerprint) const {
  for (const auto& [name, s] : structs_) {
    if (Fingerprint(name) == fingerprint) return &s;
  }
  return nullptr;
}

const LcmStruct* LcmSchema::Find(const std::string& full_name) const {
  const auto s = structs_.find(full_name);
  return s == structs_.end() ? nullptr : &s->second;
}

}  // namespace hmpc
