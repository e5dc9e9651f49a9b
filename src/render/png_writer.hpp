// PNG files through libpng: RGBA8 images with text chunks (the scene and the simulated time).
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "render/renderer.hpp"

namespace pancake::render {

// writes an RGBA8 image (top row first) with tEXt chunks KEY -> VALUE (keywords of 1..79
// Latin-1 characters); std::runtime_error on failure
void write_png(const std::filesystem::path& file, const Image& image,
               const std::map<std::string, std::string>& text = {});

struct PngFile {
  Image image;                               // converted to RGBA8
  std::map<std::string, std::string> text;   // its text chunks
};

// reads any PNG (converted to RGBA8) with its text chunks; pancake::InputError on failure
PngFile read_png(const std::filesystem::path& file);

}  // namespace pancake::render
