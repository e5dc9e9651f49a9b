// Numbers in CSV files: the shortest text that reads back to the same double, so files are
// exact records of the state and identical runs give identical bytes.
#pragma once

#include <charconv>
#include <cmath>
#include <string>

namespace pancake {

inline void append_number(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
    return;
  }
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

}  // namespace pancake
