#include "runtime/util/json_writer.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace hmpc {

std::string JsonQuote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof(buffer), "\\u%04x", c);
          out += buffer;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string JsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  char buffer[40];
  if (v == std::floor(v) && std::fabs(v) < 1e15) {  // whole numbers as such: 50, not 5e+01
    std::snprintf(buffer, sizeof(buffer), "%.0f", v);
    return buffer;
  }
  for (int digits = 1; digits <= 17; digits++) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", digits, v);
    if (std::strtod(buffer, nullptr) == v) break;
  }
  return buffer;
}

JsonObject& JsonObject::Add(const std::string& key, double value) {
  fields_.emplace_back(key, JsonNumber(value));
  return *this;
}
JsonObject& JsonObject::Add(const std::string& key, int value) {
  fields_.emplace_back(key, std::to_string(value));
  return *this;
}
JsonObject& JsonObject::Add(const std::string& key, bool value) {
  fields_.emplace_back(key, value ? "true" : "false");
  return *this;
}
JsonObject& JsonObject::Add(const std::string& key, const std::string& value) {
  fields_.emplace_back(key, JsonQuote(value));
  return *this;
}
JsonObject& JsonObject::Add(const std::string& key, const JsonObject& value) {
  fields_.emplace_back(key, value.str());
  return *this;
}
JsonObject& JsonObject::AddRaw(const std::string& key, const std::vector<std::string>& values) {
  std::string array = "[";
  for (size_t i = 0; i < values.size(); i++) array += (i ? "," : "") + values[i];
  fields_.emplace_back(key, array + "]");
  return *this;
}
JsonObject& JsonObject::Add(const std::string& key, const std::vector<double>& values) {
  std::vector<std::string> numbers;
  for (const double v : values) numbers.push_back(JsonNumber(v));
  return AddRaw(key, numbers);
}

std::string JsonObject::str() const {
  std::string out = "{";
  for (size_t i = 0; i < fields_.size(); i++) {
    out += (i ? "," : "") + JsonQuote(fields_[i].first) + ":" + fields_[i].second;
  }
  return out + "}";
}

}  // namespace hmpc
