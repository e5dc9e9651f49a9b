#include "io/profile.hpp"

#include <cmath>

#include "io/atomic_file.hpp"
#include "io/csv.hpp"

namespace pancake {

namespace {
std::size_t bin_count(double length) {
  return length > 0.0 ? static_cast<std::size_t>(std::ceil(length)) : 0;
}
double bin_length(std::size_t i, double length) {
  return std::min(1.0, length - static_cast<double>(i));
}
}  // namespace

std::vector<double> thickness_profile(const FloeArrays& floes, double floe_volume, double length,
                                      double width) {
  const std::size_t n = bin_count(length);
  std::vector<double> volume(n, 0.0);
  for (const Vec3& p : floes.position) {
    const double x = p.x();
    if (!(x >= 0.0 && x < length)) continue;
    const auto i = std::min(n - 1, static_cast<std::size_t>(std::floor(x)));
    volume[i] += floe_volume;
  }
  for (std::size_t i = 0; i < n; ++i) volume[i] /= bin_length(i, length) * width;
  return volume;
}

void ProfileRecorder::add(double t, const FloeArrays& floes) {
  const std::vector<double> h = thickness_profile(floes, volume_, length_, width_);
  for (std::size_t i = 0; i < h.size(); ++i) {
    append_number(text_, t);
    text_ += ',';
    append_number(text_, static_cast<double>(i) + 0.5 * bin_length(i, length_));
    text_ += ',';
    append_number(text_, h[i]);
    text_ += '\n';
  }
}

void ProfileRecorder::write(const std::filesystem::path& file) const { write_file_atomic(file, text_); }

}  // namespace pancake
