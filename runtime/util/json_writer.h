// A small writer for the JSON reports of the command-line program.
#pragma once

#include <string>
#include <vector>

namespace hmpc {

/// Builds one JSON object. Keys keep their insertion order, so reports are stable and diffable.
class JsonObject {
 public:
  JsonObject& Add(const std::string& key, double value);
  JsonObject& Add(const std::string& key, int value);
  JsonObject& Add(const std::string& key, bool value);
  JsonObject& Add(const std::string& key, const std::string& value);
  JsonObject& Add(const std::string& key, const char* value) { return Add(key, std::string(value)); }
  JsonObject& Add(const std::string& key, const JsonObject& value);
  /// Adds an array of already-serialized JSON values.
  JsonObject& AddRaw(const std::string& key, const std::vector<std::string>& values);
  JsonObject& Add(const std::string& key, const std::vector<double>& values);

  std::string str() const;

 private:
  std::vector<std::pair<std::string, std::string>> fields_;
};

/// JSON string literal for `s`, quotes included.
std::string JsonQuote(const std::string& s);

/// JSON number for `v`: whole numbers below 1e15 as integers, others in the shortest form that reads back exactly;
/// null for NaN and infinities.
std::string JsonNumber(double v);

}  // namespace hmpc
