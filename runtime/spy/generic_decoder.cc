#include "runtime/spy/generic_decoder.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>

#include "runtime/util/json_writer.h"

namespace hmpc {
namespace {

struct DecodeError {
  std::string why;
};

class Reader {
 public:
  Reader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  uint64_t Bits(int bytes) {
    if (position_ + bytes > size_) {
      throw DecodeError{"message ends early (at byte " + std::to_string(position_) + " of " + std::to_string(size_) + ")"};
    }
    uint64_t v = 0;
    for (int i = 0; i < bytes; i++) v = (v << 8) | data_[position_++];
    return v;
  }
  std::string String() {
    const int32_t length = static_cast<int32_t>(Bits(4));
    if (length < 1) throw DecodeError{"bad string length " + std::to_string(length)};
    if (static_cast<size_t>(length) > size_ - position_) {
      throw DecodeError{"message ends early (a string of " + std::to_string(length) + " bytes at byte " +
                        std::to_string(position_) + " of " + std::to_string(size_) + ")"};
    }
    std::string s(reinterpret_cast<const char*>(data_ + position_), static_cast<size_t>(length - 1));
    position_ += static_cast<size_t>(length);
    return s;
  }
  size_t remaining() const { return size_ - position_; }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t position_ = 0;
};

std::string Number(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  return JsonNumber(v);
}

class Decoder {
 public:
  Decoder(const LcmSchema& schema, Reader* reader, std::vector<DecodedField>* out, bool values)
      : schema_(schema), r_(*reader), out_(*out), values_(values) {}

  void Struct(const LcmStruct& s, const std::string& prefix, int depth) {
    if (depth > 32) throw DecodeError{"types nested more than 32 deep"};
    std::map<std::string, int64_t> integers;  // this struct's integer members, for array sizes
    for (const LcmMember& m : s.members) {
      int64_t count = 1;
      for (const LcmDimension& d : m.dimensions) {
        int64_t n = 0;
        if (d.constant) {
          n = std::atoll(d.size.c_str());
        } else {
          const auto found = integers.find(d.size);
          if (found == integers.end()) throw DecodeError{"array size '" + d.size + "' of " + m.name + " is not an earlier integer member"};
          n = found->second;
        }
        if (n < 0) throw DecodeError{"array " + m.name + " has size " + std::to_string(n)};
        if (n > static_cast<int64_t>(r_.remaining())) throw DecodeError{"array " + m.name + " is larger than the message"};
        count *= n;
        // Every element takes a byte at least: a size beyond the bytes left is a lie, refused before any allocation.
        if (count > static_cast<int64_t>(r_.remaining())) throw DecodeError{"array " + m.name + " is larger than the message"};
      }
      const std::string path = prefix + m.name;
      if (IsLcmPrimitive(m.type)) {
        DecodedField f;
        f.path = path;
        f.type = m.type;
        f.array = !m.dimensions.empty();
        for (int64_t i = 0; i < count; i++) {
          std::string v = Primitive(m.type, &integers, m.dimensions.empty() ? m.name : "");
          if (values_) f.values.push_back(std::move(v));
        }
        if (values_) out_.push_back(f);
      } else {
        const LcmStruct* nested = schema_.Find(m.type);
        if (!nested) throw DecodeError{"no definition of type " + m.type};
        for (int64_t i = 0; i < count; i++) {
          Struct(*nested, path + (m.dimensions.empty() ? "" : "[" + std::to_string(i) + "]") + ".", depth + 1);
        }
      }
    }
  }

 private:
  std::string Primitive(const std::string& type, std::map<std::string, int64_t>* integers, const std::string& scalar_name) {
    int64_t integer = 0;
    bool is_integer = true;
    std::string text;
    if (type == "int8_t") {
      integer = static_cast<int8_t>(r_.Bits(1));
    } else if (type == "int16_t") {
      integer = static_cast<int16_t>(r_.Bits(2));
    } else if (type == "int32_t") {
      integer = static_cast<int32_t>(r_.Bits(4));
    } else if (type == "int64_t") {
      integer = static_cast<int64_t>(r_.Bits(8));
    } else if (type == "byte") {
      integer = static_cast<uint8_t>(r_.Bits(1));
    } else if (type == "boolean") {
      is_integer = false;
      text = r_.Bits(1) ? "true" : "false";
    } else if (type == "float") {
      is_integer = false;
      const uint32_t bits = static_cast<uint32_t>(r_.Bits(4));
      float f;
      std::memcpy(&f, &bits, 4);
      if (values_) text = Number(f);
    } else if (type == "double") {
      is_integer = false;
      const uint64_t bits = r_.Bits(8);
      double d;
      std::memcpy(&d, &bits, 8);
      if (values_) text = Number(d);
    } else {  // string
      is_integer = false;
      text = JsonQuote(r_.String());
    }
    if (is_integer) {
      if (values_) text = std::to_string(integer);
      if (!scalar_name.empty()) (*integers)[scalar_name] = integer;
    }
    return text;
  }

  const LcmSchema& schema_;
  Reader& r_;
  std::vector<DecodedField>& out_;
  bool values_;
};

}  // namespace

bool DecodeMessage(const LcmSchema& schema, const uint8_t* data, size_t size, DecodedMessage* out, std::string* why,
                   bool values) {
  out->fields.clear();
  out->type = nullptr;
  try {
    Reader reader(data, size);
    const int64_t fingerprint = static_cast<int64_t>(reader.Bits(8));
    const LcmStruct* type = schema.FindByFingerprint(fingerprint);
    if (!type) {
      char text[64];
      std::snprintf(text, sizeof(text), "unknown fingerprint 0x%016llx", static_cast<unsigned long long>(fingerprint));
      *why = text;
      return false;
    }
    Decoder decoder(schema, &reader, &out->fields, values);
    decoder.Struct(*type, "", 0);
    if (reader.remaining() != 0) {
      *why = std::to_string(reader.remaining()) + " bytes left over after decoding " + type->full_name();
      return false;
    }
    out->type = type;
    return true;
  } catch (const DecodeError& e) {
    *why = e.why;
    return false;
  }
}

std::string FormatMessageText(const DecodedMessage& message, size_t max_values) {
  std::string out;
  for (const DecodedField& f : message.fields) {
    out += "  " + f.path;
    if (f.array) {
      out += "[" + std::to_string(f.values.size()) + "] = [";
      for (size_t i = 0; i < f.values.size() && i < max_values; i++) out += (i ? ", " : "") + f.values[i];
      if (f.values.size() > max_values) out += ", ...";
      out += "]";
    } else {
      out += " = " + (f.values.empty() ? std::string() : f.values[0]);
    }
    out += "\n";
  }
  return out;
}

std::string FormatMessageJson(const DecodedMessage& message) {
  std::string out = "{";
  bool first = true;
  for (const DecodedField& f : message.fields) {
    out += (first ? "" : ",") + JsonQuote(f.path) + ":";
    first = false;
    auto value = [](const std::string& v) {
      if (v == "nan" || v == "inf" || v == "-inf") return std::string("null");
      return v;
    };
    if (f.array) {
      out += "[";
      for (size_t i = 0; i < f.values.size(); i++) out += (i ? "," : "") + value(f.values[i]);
      out += "]";
    } else {
      out += f.values.empty() ? "null" : value(f.values[0]);
    }
  }
  return out + "}";
}

}  // namespace hmpc
