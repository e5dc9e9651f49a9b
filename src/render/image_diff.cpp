#include "render/image_diff.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/errors.hpp"

namespace pancake::render {

namespace {
void require_same_size(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height) {
    std::string msg = "images differ in size: ";
    msg += std::to_string(a.width);
    msg += 'x';
    msg += std::to_string(a.height);
    msg += " and ";
    msg += std::to_string(b.width);
    msg += 'x';
    msg += std::to_string(b.height);
    throw InputError(msg);
  }
  const std::size_t bytes = std::size_t(a.width) * std::size_t(a.height) * 4;
  if (a.rgba.size() != bytes || b.rgba.size() != bytes) throw InputError("image has the wrong number of bytes");
}
}  // namespace

DiffResult compare_images(const Image& a, const Image& b, double threshold) {
  require_same_size(a, b);
  DiffResult r;
  r.width = a.width;
  r.height = a.height;
  const std::size_t pixels = std::size_t(a.width) * std::size_t(a.height);
  std::uint64_t sum = 0;
  for (std::size_t p = 0; p < pixels; ++p) {
    int worst = 0;
    for (int k = 0; k < 3; ++k) {
      const int d = std::abs(int(a.rgba[p * 4 + k]) - int(b.rgba[p * 4 + k]));
      sum += std::uint64_t(d);
      worst = std::max(worst, d);
    }
    r.max_error = std::max(r.max_error, worst);
    if (worst > threshold) ++r.pixels_over;
  }
  r.mean_error = pixels ? double(sum) / double(3 * pixels) : 0.0;
  r.fraction_over = pixels ? double(r.pixels_over) / double(pixels) : 0.0;
  return r;
}

Image difference_image(const Image& a, const Image& b, double threshold, double gain) {
  require_same_size(a, b);
  Image out;
  out.width = a.width;
  out.height = a.height;
  out.rgba.resize(a.rgba.size());
  for (std::size_t p = 0; p < a.rgba.size() / 4; ++p) {
    int worst = 0;
    for (int k = 0; k < 3; ++k) {
      const int d = std::abs(int(a.rgba[p * 4 + k]) - int(b.rgba[p * 4 + k]));
      worst = std::max(worst, d);
      out.rgba[p * 4 + k] = std::uint8_t(std::min(255.0, gain * d));
    }
    if (worst > threshold) {
      out.rgba[p * 4 + 0] = 255;
      out.rgba[p * 4 + 1] = 0;
      out.rgba[p * 4 + 2] = 255;
    }
    out.rgba[p * 4 + 3] = 255;
  }
  return out;
}

std::string describe(const DiffResult& r, const DiffTolerance& tol) {
  char text[256];
  std::snprintf(text, sizeof text,
                "%dx%d: mean error %.4f (allowed %.4g), max error %d, %zu pixels (%.4f%%, allowed %.4g%%) past %g",
                r.width, r.height, r.mean_error, tol.max_mean, r.max_error, r.pixels_over, 100.0 * r.fraction_over,
                100.0 * tol.max_fraction, tol.threshold);
  return text;
}

}  // namespace pancake::render
