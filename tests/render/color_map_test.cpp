// What the floes are coloured by: the variables' names, the layer count, the map's ends.
#include "render/color_map.hpp"

#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "scene/scene_file.hpp"

namespace pancake::render {
namespace {

SnapshotFloe at(double x, double y, double z) {
  SnapshotFloe f;
  f.position = {x, y, z};
  return f;
}

TEST(ColorMap, VariableNames) {
  EXPECT_EQ(parse_color_by("height"), ColorBy::height);
  EXPECT_EQ(parse_color_by("speed"), ColorBy::speed);
  EXPECT_EQ(parse_color_by("layer"), ColorBy::layer);
  try {
    parse_color_by("colour");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("height, speed or layer"), std::string::npos) << e.what();
  }
}

TEST(ColorMap, ViridisEnds) {
  // matplotlib's viridis: #440154 at 0, #fde725 at 1 (the polynomial fit is within a few levels)
  const Rgb lo = viridis(0.0), hi = viridis(1.0);
  EXPECT_NEAR(lo[0], 0x44, 4);
  EXPECT_NEAR(lo[1], 0x01, 4);
  EXPECT_NEAR(lo[2], 0x54, 4);
  EXPECT_NEAR(hi[0], 0xfd, 4);
  EXPECT_NEAR(hi[1], 0xe7, 4);
  EXPECT_NEAR(hi[2], 0x25, 6);
  EXPECT_EQ(viridis(-1.0), lo);
  EXPECT_EQ(viridis(2.0), hi);
}

TEST(ColorMap, LayerCountsTheFloesUnderTheCentre) {
  const std::vector<SnapshotFloe> floes = {
      at(10.0, 4.0, 0.0),    // bottom of a stack of three: 1
      at(10.3, 4.0, 0.17),   // on it: 2
      at(10.1, 4.2, 0.34),   // on both: 3
      at(12.0, 4.0, 0.5),    // alone, high up: still 1
      at(10.0, 0.1, 0.0),    // across the periodic seam (width 8.75) from the next one: 1
      at(10.0, 8.6, 0.17),   // 0.25 m from the one at y = 0.1 through the seam: 2
      at(10.9, 4.0, -0.1),   // lowest of all, 0.6 m or more from the others: 1
  };
  const auto layer = floe_layers(floes, 0.5, 8.75);
  EXPECT_EQ(layer, (std::vector<double>{1, 2, 3, 1, 1, 2, 1}));
}

TEST(ColorMap, PosesCarryTheChosenValue) {
  const Scene scene = parse_scene_text("[run]\nduration = 1.0\n[floes]\nconcentration = 0.1\n", "s.toml");
  SnapshotFloe f = at(1.0, 2.0, 0.3);
  f.velocity = {3.0, 0.0, 4.0};
  EXPECT_DOUBLE_EQ(floe_poses({f}, ColorBy::height, scene)[0].value, 0.3);
  EXPECT_DOUBLE_EQ(floe_poses({f}, ColorBy::speed, scene)[0].value, 5.0);
  EXPECT_DOUBLE_EQ(floe_poses({f}, ColorBy::layer, scene)[0].value, 1.0);
  const ColorScale s = color_scale(ColorBy::layer, scene);
  EXPECT_EQ(s.min, 1.0);
  EXPECT_TRUE(s.open_top);
}

}  // namespace
}  // namespace pancake::render
