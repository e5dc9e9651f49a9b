#include "render/png_writer.hpp"

#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "test_support.hpp"

namespace pancake::render {
namespace {

TEST(PngWriter, RoundTripKeepsPixelsAndTextChunks) {
  pancake::testing::TempDir dir("pancake-png");
  Image img;
  img.width = 6;
  img.height = 4;
  for (int i = 0; i < 6 * 4 * 4; ++i) img.rgba.push_back(std::uint8_t((i * 37) % 256));
  const auto file = dir / "frame.png";
  write_png(file, img, {{"Scene", "scenes/default.toml"}, {"Simulated time", "12.5 s"}});
  const PngFile back = read_png(file);
  EXPECT_EQ(back.image.width, 6);
  EXPECT_EQ(back.image.height, 4);
  EXPECT_EQ(back.image.rgba, img.rgba);
  EXPECT_EQ(back.text.at("Scene"), "scenes/default.toml");
  EXPECT_EQ(back.text.at("Simulated time"), "12.5 s");
}

TEST(PngWriter, WrongByteCountAndUnreadableFilesAreErrors) {
  pancake::testing::TempDir dir("pancake-png");
  Image bad;
  bad.width = 2;
  bad.height = 2;
  bad.rgba.resize(3);
  EXPECT_THROW(write_png(dir / "bad.png", bad), std::runtime_error);
  pancake::testing::write_file(dir / "not.png", "this is no PNG");
  EXPECT_THROW(read_png(dir / "not.png"), InputError);
  EXPECT_THROW(read_png(dir / "missing.png"), InputError);
}

}  // namespace
}  // namespace pancake::render
