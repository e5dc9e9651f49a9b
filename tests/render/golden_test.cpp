// Visual regression: small deterministic scenes (a few floes, a wave, the barrier, the
// overlays and each colour variable) rendered at 160x90 and compared with the PNGs in
// tests/golden/ by the comparison `pancake diff` uses. On a failure the actual image and an
// amplified difference image are written under the build folder (the message says where);
// PANCAKE_UPDATE_GOLDEN=1 rewrites the goldens instead.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>

#include "render/frame_maker.hpp"
#include "render/gl_context.hpp"
#include "render/image_diff.hpp"
#include "render/png_writer.hpp"
#include "scene/scene_file.hpp"

namespace pancake::render {
namespace {

namespace fs = std::filesystem;

const fs::path golden_dir = fs::path(PANCAKE_TEST_SCENES).parent_path() / "golden";
const fs::path failure_dir = fs::path(PANCAKE_BINARY).parent_path() / "golden-failures";

// the channel of the paper, shortened: water, waves, a barrier at x = 100 and a camera close on it
const std::string kChannel = R"(
[run]
duration = 1.0
[domain]
length = 100.0
width = 8.75
[floes]
diameter = 1.0
thickness = 0.167
concentration = 0.1
[gravity]
[contact]
[water]
[barrier]
position = 100.0
[render.cameras.close]
position = [94.0, -5.0, 4.0]
target = [97.0, 4.4, 0.0]
fov = 45.0
)";

SnapshotFloe floe(double x, double y, double z, double tilt = 0.0, double speed = 0.0) {
  SnapshotFloe f;
  f.position = {x, y, z};
  f.orientation = {std::cos(0.5 * tilt), std::sin(0.5 * tilt), 0.0, 0.0};  // tilted about x
  f.velocity = {speed, 0.0, 0.0};
  return f;
}

struct GoldenCase {
  std::string name;
  std::string scene_extra;  // TOML appended to kChannel
  ColorBy color = ColorBy::height;
  bool overlay = false;
  double t = 0.0;
  std::vector<SnapshotFloe> floes;
};

void PrintTo(const GoldenCase& c, std::ostream* os) { *os << c.name; }

std::vector<GoldenCase> cases() {
  std::vector<GoldenCase> c;
  // a few floes on calm water in front of the barrier
  c.push_back({"calm_floes", "", ColorBy::height, false, 0.0,
               {floe(95.0, 3.0, 0.0), floe(96.2, 4.5, 0.02), floe(97.5, 3.4, 0.0), floe(98.7, 5.0, 0.05, 0.3),
                floe(99.4, 2.2, 0.0)}});
  // a wave crest at the barrier: floes riding it, partly under water, with the overlays
  GoldenCase wave{"wave_overlay", "[waves]\nheight = 3.5\nlength = 100.0\n", ColorBy::height, true, 0.0, {}};
  wave.t = 0.0;
  for (int i = 0; i < 8; ++i)
    wave.floes.push_back(floe(94.0 + 0.8 * i, 2.0 + 0.6 * i, 1.2 - 0.1 * i, 0.2 * std::sin(i), 0.0));
  c.push_back(wave);
  // a pile against the barrier coloured by layer (1..4), legend on
  GoldenCase pile{"pile_layer", "", ColorBy::layer, true, 0.0, {}};
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i <= k; ++i) pile.floes.push_back(floe(99.4 - 0.3 * i, 3.5 + 0.8 * k, 0.17 * i, 0.1 * i));
  c.push_back(pile);
  // speed: a fast floe and a still one
  c.push_back({"speed", "", ColorBy::speed, true, 0.0,
               {floe(96.0, 3.0, 0.0, 0.0, 0.0), floe(97.6, 4.6, 0.0, 0.0, 1.0), floe(99.0, 6.0, 0.0, 0.0, 2.0)}});
  return c;
}

Image render_case(GlBackend backend, const GoldenCase& gc) {
  const Scene scene = parse_scene_text(kChannel + gc.scene_extra, gc.name + ".toml");
  auto ctx = create_gl_context(backend);
  FrameOptions fo;
  fo.width = 160;
  fo.height = 90;
  fo.camera = "close";
  fo.color = gc.color;
  fo.overlay = gc.overlay;
  FrameMaker maker(*ctx, scene, fo);
  return maker.frame(gc.floes, gc.t);
}

class Golden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, MatchesTheCommittedImage) {
  const GoldenCase& gc = GetParam();
  const Image actual = render_case(GlBackend::osmesa, gc);
  const fs::path golden = golden_dir / (gc.name + ".png");
  const char* update = std::getenv("PANCAKE_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    write_png(golden, actual, {{"Comment", "pancake golden image: tests/render/golden_test.cpp"}});
    std::printf("updated %s\n", golden.c_str());
    return;
  }
  fs::create_directories(failure_dir);
  const fs::path actual_file = failure_dir / (gc.name + ".actual.png");
  const fs::path diff_file = failure_dir / (gc.name + ".diff.png");
  if (!fs::exists(golden)) {
    write_png(actual_file, actual);
    FAIL() << golden << " is missing; the actual image is " << actual_file
           << " (PANCAKE_UPDATE_GOLDEN=1 writes the goldens)";
  }
  const Image expected = read_png(golden).image;
  const DiffTolerance tol{16.0, 0.5, 0.002};
  ASSERT_EQ(expected.width, actual.width);
  ASSERT_EQ(expected.height, actual.height);
  const DiffResult r = compare_images(expected, actual, tol.threshold);
  if (!r.within(tol)) {
    write_png(actual_file, actual);
    write_png(diff_file, difference_image(expected, actual, tol.threshold));
    ADD_FAILURE() << gc.name << " differs from " << golden << ": " << describe(r, tol) << "\n  actual image: "
                  << actual_file << "\n  difference x8 (magenta past the threshold): " << diff_file
                  << "\n  (PANCAKE_UPDATE_GOLDEN=1 rewrites the goldens when the change is intended)";
  } else {
    fs::remove(actual_file);
    fs::remove(diff_file);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, Golden, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<GoldenCase>& info) { return info.param.name; });

TEST(GoldenBackends, OsMesaAndEglGiveIdenticalPixels) {
  try {
    create_gl_context(GlBackend::egl);
  } catch (const std::exception& e) {
    GTEST_SKIP() << "EGL cannot be opened here: " << e.what();
  }
  for (const GoldenCase& gc : cases()) {
    const Image a = render_case(GlBackend::osmesa, gc);
    const Image b = render_case(GlBackend::egl, gc);
    const DiffResult r = compare_images(a, b, 0);
    EXPECT_EQ(r.max_error, 0) << gc.name << ": " << describe(r, {0, 0, 0});
  }
}

}  // namespace
}  // namespace pancake::render
