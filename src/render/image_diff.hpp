// Image comparison for visual regression: mean and largest per-channel error, and the fraction
// of pixels where some channel differs by more than a threshold. Shared by `pancake diff` and
// the golden-image tests, so that both judge a frame the same way.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

#include "render/renderer.hpp"

namespace pancake::render {

struct DiffTolerance {
  double threshold = 16.0;     // a pixel differs when a channel differs by more (8-bit levels)
  double max_mean = 0.5;       // largest mean absolute channel error allowed (8-bit levels)
  double max_fraction = 0.001; // largest fraction of differing pixels allowed
};

struct DiffResult {
  int width = 0, height = 0;
  double mean_error = 0.0;       // mean |a - b| over the R, G, B channels of every pixel
  int max_error = 0;             // largest |a - b| of any channel
  std::size_t pixels_over = 0;   // pixels where a channel differs by more than the threshold
  double fraction_over = 0.0;    // pixels_over / pixel count
  bool within(const DiffTolerance& tol) const {
    return mean_error <= tol.max_mean && fraction_over <= tol.max_fraction;
  }
};

// compares two RGBA8 images of the same size (alpha is ignored: frames are opaque);
// different sizes are a pancake::InputError giving both
DiffResult compare_images(const Image& a, const Image& b, double threshold);

// |a - b| per channel times `gain`, clamped to 255, opaque; pixels past the threshold are
// marked in magenta so that a small error is easy to find
Image difference_image(const Image& a, const Image& b, double threshold, double gain = 8.0);

// "mean 0.12, max 40, 0.031% of pixels past 16" for messages
std::string describe(const DiffResult& r, const DiffTolerance& tol);

}  // namespace pancake::render
