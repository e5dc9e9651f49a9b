#include "render/png_writer.hpp"

#include <png.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include "core/errors.hpp"

namespace pancake::render {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

[[noreturn]] void png_error_handler(png_structp png, png_const_charp message) {
  std::string* where = static_cast<std::string*>(png_get_error_ptr(png));
  *where = message;
  png_longjmp(png, 1);
}
void png_warning_handler(png_structp, png_const_charp) {}

}  // namespace

void write_png(const std::filesystem::path& file, const Image& image, const std::map<std::string, std::string>& text) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != std::size_t(image.width) * std::size_t(image.height) * 4)
    throw std::runtime_error(file.string() + ": image of " + std::to_string(image.width) + "x" +
                             std::to_string(image.height) + " has the wrong number of bytes");
  std::unique_ptr<std::FILE, FileCloser> out(std::fopen(file.c_str(), "wb"));
  if (!out) throw std::runtime_error(file.string() + ": cannot write: " + std::strerror(errno));
  std::string error;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, png_error_handler, png_warning_handler);
  if (!png) throw std::runtime_error(file.string() + ": libpng cannot start");
  png_infop info = png_create_info_struct(png);
  std::vector<png_text> chunks;
  std::vector<png_bytep> rows(std::size_t(image.height));
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(file.string() + ": " + error);
  }
  png_init_io(png, out.get());
  png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8, PNG_COLOR_TYPE_RGBA,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 3);  // frames: fast beats small
  for (const auto& [key, value] : text) {
    png_text t{};
    t.compression = PNG_TEXT_COMPRESSION_NONE;
    t.key = const_cast<char*>(key.c_str());
    t.text = const_cast<char*>(value.c_str());
    t.text_length = value.size();
    chunks.push_back(t);
  }
  if (!chunks.empty()) png_set_text(png, info, chunks.data(), int(chunks.size()));
  for (int y = 0; y < image.height; ++y)
    rows[std::size_t(y)] = const_cast<png_bytep>(image.rgba.data() + std::size_t(y) * std::size_t(image.width) * 4);
  png_set_rows(png, info, rows.data());
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(out.get()) != 0) throw std::runtime_error(file.string() + ": cannot write: " + std::strerror(errno));
}

PngFile read_png(const std::filesystem::path& file) {
  std::unique_ptr<std::FILE, FileCloser> in(std::fopen(file.c_str(), "rb"));
  if (!in) throw InputError(file.string() + ": cannot read: " + std::strerror(errno));
  std::string error;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, png_error_handler, png_warning_handler);
  if (!png) throw InputError(file.string() + ": libpng cannot start");
  png_infop info = png_create_info_struct(png);
  PngFile result;
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(file.string() + ": not a readable PNG: " + error);
  }
  png_init_io(png, in.get());
  png_read_info(png, info);
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  const int w = int(png_get_image_width(png, info));
  const int h = int(png_get_image_height(png, info));
  result.image.width = w;
  result.image.height = h;
  result.image.rgba.resize(std::size_t(w) * std::size_t(h) * 4);
  rows.resize(std::size_t(h));
  for (int y = 0; y < h; ++y) rows[std::size_t(y)] = result.image.rgba.data() + std::size_t(y) * std::size_t(w) * 4;
  png_read_image(png, rows.data());
  png_read_end(png, info);
  png_textp chunks = nullptr;
  const int n = png_get_text(png, info, &chunks, nullptr);
  for (int i = 0; i < n; ++i) result.text[chunks[i].key] = std::string(chunks[i].text, chunks[i].text_length);
  png_destroy_read_struct(&png, &info, nullptr);
  return result;
}

}  // namespace pancake::render
