// A small JSON writer for run.json (objects, arrays, numbers with full precision, strings).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace pancake {

class JsonWriter {
 public:
  JsonWriter& begin_object(std::string_view key = {});
  JsonWriter& end_object();
  JsonWriter& field(std::string_view key, std::string_view value);
  JsonWriter& field(std::string_view key, const char* value) { return field(key, std::string_view(value)); }
  JsonWriter& field(std::string_view key, double value);
  JsonWriter& field(std::string_view key, long long value);
  JsonWriter& field(std::string_view key, unsigned long long value);
  JsonWriter& field(std::string_view key, int value) { return field(key, static_cast<long long>(value)); }
  JsonWriter& field(std::string_view key, bool value);  // true / false
  JsonWriter& field(std::string_view key, const std::vector<double>& values);
  JsonWriter& field(std::string_view key, const std::vector<std::string>& values);
  std::string str() const { return out_ + "\n"; }

 private:
  void key(std::string_view k);
  void comma();
  std::string out_;
  std::vector<bool> first_{};
  int depth_ = 0;
};

std::string json_escape(std::string_view s);
// shortest text that reads back to the same double; non-finite values become null
std::string json_number(double v);

}  // namespace pancake
