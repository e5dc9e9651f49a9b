// The image comparison shared by the golden tests and `pancake diff`: its numbers, its
// difference image, and the command's exit statuses.
#include "render/image_diff.hpp"

#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "render/png_writer.hpp"
#include "test_support.hpp"

namespace pancake::render {
namespace {

using pancake::testing::contains;
using pancake::testing::run_pancake;
using pancake::testing::shell_quote;

Image flat(int w, int h, std::uint8_t v) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.assign(std::size_t(w) * std::size_t(h) * 4, v);
  for (std::size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
  return img;
}

TEST(ImageDiff, IdenticalImagesHaveNoError) {
  const Image a = flat(20, 10, 100);
  const DiffResult r = compare_images(a, a, 16);
  EXPECT_EQ(r.mean_error, 0.0);
  EXPECT_EQ(r.max_error, 0);
  EXPECT_EQ(r.pixels_over, 0u);
  EXPECT_TRUE(r.within({}));
}

TEST(ImageDiff, CountsMeanMaxAndPixelsPastTheThreshold) {
  const Image a = flat(10, 10, 100);
  Image b = a;
  b.rgba[0] = 160;           // pixel 0, red: 60 levels off
  b.rgba[4 * 5 + 1] = 110;   // pixel 5, green: 10 levels, under the threshold
  b.rgba[4 * 7 + 3] = 0;     // alpha is not compared
  const DiffResult r = compare_images(a, b, 16);
  EXPECT_EQ(r.max_error, 60);
  EXPECT_NEAR(r.mean_error, 70.0 / 300.0, 1e-12);
  EXPECT_EQ(r.pixels_over, 1u);
  EXPECT_DOUBLE_EQ(r.fraction_over, 0.01);
  EXPECT_FALSE(r.within({16, 0.5, 0.001}));
  EXPECT_TRUE(r.within({16, 0.5, 0.02}));
  EXPECT_FALSE(r.within({16, 0.1, 0.02}));  // the mean counts too
}

TEST(ImageDiff, DifferenceImageAmplifiesAndMarksPixelsPastTheThreshold) {
  const Image a = flat(4, 1, 100);
  Image b = a;
  b.rgba[0] = 110;  // 10 levels: amplified x8 = 80
  b.rgba[4] = 200;  // past the threshold: magenta
  const Image d = difference_image(a, b, 16, 8);
  EXPECT_EQ(d.rgba[0], 80);
  EXPECT_EQ(d.rgba[1], 0);
  EXPECT_EQ((std::array<int, 3>{d.rgba[4], d.rgba[5], d.rgba[6]}), (std::array<int, 3>{255, 0, 255}));
  EXPECT_EQ(d.rgba[8], 0);
  EXPECT_EQ(d.rgba[11], 255);
}

TEST(ImageDiff, DifferentSizesAreBadInput) {
  EXPECT_THROW(compare_images(flat(4, 4, 0), flat(4, 5, 0), 16), InputError);
}

class DiffCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    write_png(dir / "a.png", flat(32, 16, 100));
    Image b = flat(32, 16, 100);
    for (int i = 0; i < 40; ++i) b.rgba[std::size_t(i) * 4] = 200;  // 40 of 512 pixels
    write_png(dir / "b.png", b);
    write_png(dir / "small.png", flat(16, 16, 100));
    pancake::testing::write_file(dir / "text.png", "not a png\n");
  }
  std::string q(const std::string& name) { return shell_quote(dir / name); }
  pancake::testing::TempDir dir{"pancake-diff"};
};

TEST_F(DiffCommand, SameImageExitsZero) {
  const auto r = run_pancake("diff " + q("a.png") + " " + q("a.png"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "max error 0")) << r.output;
}

TEST_F(DiffCommand, DifferentImageExitsOneAndWritesTheDifference) {
  const auto r = run_pancake("diff " + q("a.png") + " " + q("b.png") + " --out " + q("d.png"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "max error 100")) << r.output;
  EXPECT_TRUE(contains(r.output, "40 pixels")) << r.output;
  const PngFile d = read_png(dir / "d.png");
  EXPECT_EQ(d.image.width, 32);
  EXPECT_EQ(d.image.rgba[0], 255);  // magenta
  EXPECT_EQ(d.image.rgba[1], 0);
}

TEST_F(DiffCommand, LooserThresholdsAccept) {
  const auto r = run_pancake("diff " + q("a.png") + " " + q("b.png") +
                             " --threshold 100 --max-mean 20 --max-fraction 0");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST_F(DiffCommand, BadInputExitsTwoNamingTheFile) {
  auto r = run_pancake("diff " + q("a.png") + " " + q("missing.png"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "missing.png")) << r.output;
  r = run_pancake("diff " + q("text.png") + " " + q("a.png"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "text.png")) << r.output;
  EXPECT_TRUE(contains(r.output, "PNG")) << r.output;
  r = run_pancake("diff " + q("a.png") + " " + q("small.png"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "small.png is 16x16")) << r.output;
  r = run_pancake("diff " + q("a.png") + " " + q("a.png") + " --threshold 300");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

}  // namespace
}  // namespace pancake::render
