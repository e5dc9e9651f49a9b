#include "io/json.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace pancake {

std::string json_escape(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

void JsonWriter::comma() {
  if (first_.empty()) return;
  if (!first_.back()) out_ += ",";
  first_.back() = false;
  out_ += '\n';
  out_.append(2 * depth_, ' ');
}

void JsonWriter::key(std::string_view k) {
  comma();
  if (!k.empty()) {
    out_ += json_escape(k);
    out_ += ": ";
  }
}

JsonWriter& JsonWriter::begin_object(std::string_view k) {
  if (!first_.empty()) key(k);
  out_ += "{";
  first_.push_back(true);
  ++depth_;
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  --depth_;
  first_.pop_back();
  out_ += '\n';
  out_.append(2 * depth_, ' ');
  out_ += '}';
  return *this;
}

JsonWriter& JsonWriter::field(std::string_view k, std::string_view value) {
  key(k);
  out_ += json_escape(value);
  return *this;
}

JsonWriter& JsonWriter::field(std::string_view k, double value) {
  key(k);
  out_ += json_number(value);
  return *this;
}

JsonWriter& JsonWriter::field(std::string_view k, long long value) {
  key(k);
  out_ += std::to_string(value);
  return *this;
}

JsonWriter& JsonWriter::field(std::string_view k, bool value) {
  key(k);
  out_ += value ? "true" : "false";
  return *this;
}

JsonWriter& JsonWriter::field(std::string_view k, unsigned long long value) {
  key(k);
  out_ += std::to_string(value);
  return *this;
}

JsonWriter& JsonWriter::field(std::string_view k, const std::vector<double>& values) {
  key(k);
  out_ += "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out_ += ", ";
    out_ += json_number(values[i]);
  }
  out_ += "]";
  return *this;
}

JsonWriter& JsonWriter::field(std::string_view k, const std::vector<std::string>& values) {
  key(k);
  out_ += "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out_ += ", ";
    out_ += json_escape(values[i]);
  }
  out_ += "]";
  return *this;
}

}  // namespace pancake
