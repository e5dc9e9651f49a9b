// The headless renderer: contexts on both backends, frames that show what they should, shader
// errors as FILE:LINE, frame sizes.
#include "render/renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "core/effects/waves.hpp"
#include "core/errors.hpp"
#include "render/camera.hpp"
#include "render/gl_context.hpp"
#include "scene/scene_file.hpp"
#include "test_support.hpp"

namespace pancake::render {
namespace {

using pancake::testing::contains;

// a channel with a barrier and no water: the sky shows above the floes
Scene dry_scene() {
  return parse_scene_text(R"(
[run]
duration = 1.0
[domain]
length = 100.0
width = 8.75
[floes]
diameter = 1.0
thickness = 0.167
[[floes.place]]
position = [69.0, 4.0, 0.0]
[contact]
[barrier]
position = 100.0
)",
                          "dry.toml");
}

Scene wet_scene() {
  return parse_scene_text(R"(
[run]
duration = 1.0
[domain]
length = 100.0
width = 8.75
[floes]
[[floes.place]]
position = [69.0, 4.0, 0.0]
[gravity]
[contact]
[water]
[waves]
height = 3.5
length = 100.0
[barrier]
position = 100.0
)",
                          "wet.toml");
}

// a camera looking slightly down at a point, so the top of the frame is sky
Camera level_camera(double x, double y, double z) {
  Camera c;
  c.position = {x, y - 6.0, z + 1.5};
  c.target = {x, y, z};
  c.fov = 40.0;
  return c;
}

std::size_t differing_pixels(const Image& a, const Image& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i + 3 < a.rgba.size(); i += 4)
    for (int k = 0; k < 3; ++k)
      if (std::abs(int(a.rgba[i + k]) - int(b.rgba[i + k])) > 8) {
        ++n;
        break;
      }
  return n;
}

TEST(GlContext, OsMesaGivesCoreProfile45) {
  auto ctx = create_gl_context(GlBackend::osmesa);
  EXPECT_EQ(ctx->backend(), GlBackend::osmesa);
  EXPECT_TRUE(contains(ctx->description(), "4.5")) << ctx->description();
}

TEST(GlContext, EglSurfacelessGivesCoreProfile45) {
  auto ctx = create_gl_context(GlBackend::egl);
  EXPECT_EQ(ctx->backend(), GlBackend::egl);
  EXPECT_TRUE(contains(ctx->description(), "4.5")) << ctx->description();
}

TEST(GlContext, BackendNamesAndEnvironment) {
  EXPECT_EQ(parse_gl_backend("osmesa"), GlBackend::osmesa);
  EXPECT_EQ(parse_gl_backend("egl"), GlBackend::egl);
  EXPECT_THROW(parse_gl_backend("glx"), InputError);
  ::setenv("PANCAKE_GL", "egl", 1);
  EXPECT_EQ(default_gl_backend(), GlBackend::egl);
  ::setenv("PANCAKE_GL", "nope", 1);
  EXPECT_THROW(default_gl_backend(), InputError);
  ::unsetenv("PANCAKE_GL");
  EXPECT_EQ(default_gl_backend(), GlBackend::osmesa);
}

TEST(Renderer, FloeInViewChangesPixelsAndSkyTopRowMatchesGradient) {
  auto ctx = create_gl_context(GlBackend::osmesa);
  const Scene scene = dry_scene();
  Renderer r(*ctx, 160, 120, scene);
  const Camera cam = level_camera(69.0, 4.0, 0.0);
  const Image empty = r.render({}, 0.0, cam);
  const Image one = r.render({{69.0, 4.0, 0.0}}, 0.0, cam);
  ASSERT_EQ(one.rgba.size(), 160u * 120u * 4u);
  EXPECT_GT(differing_pixels(empty, one), 200u);
  EXPECT_EQ(r.stats().drawn_near, 1u);

  // top row: the zenith end of the gradient, at the centre of the row's pixels
  const double t = (120 - 0.5) / 120.0;
  for (int x : {0, 80, 159})
    for (int k = 0; k < 3; ++k) {
      const double want = 255.0 * (Renderer::horizon_rgb[k] + t * (Renderer::zenith_rgb[k] - Renderer::horizon_rgb[k]));
      EXPECT_NEAR(one.rgba[std::size_t(x) * 4 + k], want, 1.5) << "x " << x << " channel " << k;
    }
  // bottom row is nearer the horizon colour than the top row
  const std::size_t last = std::size_t(119) * 160 * 4;
  EXPECT_GT(one.rgba[last + 0], one.rgba[0]);
  EXPECT_EQ(one.rgba[3], 255);
}

TEST(Renderer, FloeBehindTheCameraIsCulled) {
  auto ctx = create_gl_context(GlBackend::osmesa);
  Renderer r(*ctx, 64, 48, dry_scene());
  const Camera cam = level_camera(69.0, 4.0, 0.0);
  const Image empty = r.render({}, 0.0, cam);
  const Image behind = r.render({{69.0, -10.0, 0.0}}, 0.0, cam);
  EXPECT_EQ(r.stats().culled, 1u);
  EXPECT_EQ(differing_pixels(empty, behind), 0u);
}

// summed colour difference between two frames
long total_difference(const Image& a, const Image& b) {
  long sum = 0;
  for (std::size_t i = 0; i < a.rgba.size(); ++i) sum += std::abs(int(a.rgba[i]) - int(b.rgba[i]));
  return sum;
}

TEST(Renderer, FloeUnderTheWaveCrestReadsAsUnderWater) {
  auto ctx = create_gl_context(GlBackend::osmesa);
  const Scene scene = wet_scene();
  Renderer r(*ctx, 160, 120, scene);
  Camera cam;
  cam.position = {69.0, -2.0, 8.0};
  cam.target = {69.0, 4.0, 0.0};
  const Wave wave{3.5, 100.0, 9.81};
  const double trough = 0.0;                                  // eta(69, 0) < 0: the floe is dry
  const double crest = wave.k() * 69.0 / wave.omega();        // eta(69, t) = +H/2: 1.75 m of water on it
  ASSERT_LT(wave.elevation(69.0, trough), -0.5);
  ASSERT_NEAR(wave.elevation(69.0, crest), 1.75, 1e-9);
  const std::vector<FloePose> floe{{69.0, 4.0, 0.0}};
  const long dry = total_difference(r.render({}, trough, cam), r.render(floe, trough, cam));
  const long wet = total_difference(r.render({}, crest, cam), r.render(floe, crest, cam));
  EXPECT_GT(dry, 0);
  EXPECT_GT(wet, 0);           // still seen through the water
  EXPECT_LT(wet, dry * 3 / 4);  // but dimmed by it
}

TEST(Renderer, OsMesaAndEglGiveIdenticalPixels) {
  const Scene scene = wet_scene();
  std::vector<FloePose> floes;
  for (int i = 0; i < 40; ++i)
    floes.push_back({40.0 + 1.5 * i, 1.0 + 0.17 * i, 0.05 * std::sin(i), std::cos(0.1 * i), std::sin(0.1 * i), 0, 0});
  Image images[2];
  int k = 0;
  for (GlBackend b : {GlBackend::osmesa, GlBackend::egl}) {
    auto ctx = create_gl_context(b);
    Renderer r(*ctx, 128, 72, scene);
    images[k++] = r.render(floes, 1.0, select_camera(scene, "fig2", 128.0 / 72.0));
  }
  EXPECT_EQ(images[0].rgba, images[1].rgba);
}

TEST(Renderer, ShaderErrorsReadFileColonLine) {
  pancake::testing::TempDir dir("pancake-shader");
  const auto good = find_shader_dir();
  pancake::testing::write_file(dir / "bad.vert", pancake::testing::read_file(good / "sky.vert"));
  pancake::testing::write_file(dir / "bad.frag", "#version 450 core\nout vec4 c;\nvoid main() {\n  c = vec4(1.0) +;\n}\n");
  auto ctx = create_gl_context(GlBackend::osmesa);
  try {
    compile_program(*ctx, dir / "bad.vert", dir / "bad.frag");
    FAIL() << "a broken shader compiled";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), (dir / "bad.frag").string() + ":4: ")) << e.what();
  }
}

TEST(Renderer, FrameSizesMustBeEven) {
  EXPECT_EQ(parse_frame_size("1280x720"), std::make_pair(1280, 720));
  try {
    parse_frame_size("1281x720");
    FAIL() << "an odd width was accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "even")) << e.what();
  }
  EXPECT_THROW(parse_frame_size("1280x719"), InputError);
  EXPECT_THROW(parse_frame_size("wide"), InputError);
  EXPECT_THROW(parse_frame_size("0x0"), InputError);
}

TEST(Camera, Fig2FramesSixtyTwoMetresInFrontOfTheBarrier) {
  const Scene scene = wet_scene();
  const Camera c = select_camera(scene, "fig2", 16.0 / 9.0);
  EXPECT_NEAR(c.target[0], 100.0 - 31.0, 1e-9);
  EXPECT_LT(c.position[1], 0.0);  // from the -y side
  EXPECT_GT(c.position[2], 10.0); // from above
  EXPECT_THROW(select_camera(scene, "nope", 1.0), InputError);
}

}  // namespace
}  // namespace pancake::render

namespace pancake::render {
namespace {

TEST(Camera, ScenePresetsByPositionAndBySpan) {
  const Scene scene = parse_scene_text(R"(
[run]
duration = 1.0
[domain]
length = 100.0
[floes]
concentration = 0.3
[contact]
[barrier]
position = 90.0
[render]
camera = "close"
[render.cameras.close]
position = [80.0, -5.0, 6.0]
target = [85.0, 4.0, 0.0]
fov = 25.0
[render.cameras.wide]
span = 120.0
)",
                                       "cams.toml");
  const Camera close = select_camera(scene, "close", 16.0 / 9.0);
  EXPECT_EQ(close.position, (std::array<double, 3>{80.0, -5.0, 6.0}));
  EXPECT_EQ(close.target, (std::array<double, 3>{85.0, 4.0, 0.0}));
  EXPECT_DOUBLE_EQ(close.fov, 25.0);
  const Camera wide = select_camera(scene, "wide", 16.0 / 9.0);
  const Camera fig2 = select_camera(scene, "fig2", 16.0 / 9.0);
  EXPECT_NEAR(wide.target[0], 90.0 - 60.0, 1e-9);
  EXPECT_GT(wide.position[2], fig2.position[2]);  // a wider span is seen from farther
  const auto names = camera_names(scene);
  EXPECT_EQ(names.size(), 3u);
}

}  // namespace
}  // namespace pancake::render
