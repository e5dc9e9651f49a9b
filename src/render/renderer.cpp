#include "render/renderer.hpp"

#include <unistd.h>

#include <array>
#include <cmath>
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "core/effects/waves.hpp"
#include "core/errors.hpp"
#include "render/gl_functions.hpp"

namespace pancake::render {

namespace fs = std::filesystem;

std::pair<int, int> parse_frame_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0;
  std::istringstream in(text);
  if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || !in.eof() || w <= 0 || h <= 0)
    throw InputError("--size '" + text + "': expected WIDTHxHEIGHT in pixels, e.g. 1280x720");
  if (w % 2 != 0 || h % 2 != 0)
    throw InputError("--size " + text + ": width and height must both be even (video needs yuv420p), e.g. " +
                     std::to_string(w + w % 2) + "x" + std::to_string(h + h % 2));
  if (w > 8192 || h > 8192) throw InputError("--size " + text + ": at most 8192 pixels a side");
  return {w, h};
}

fs::path find_shader_dir() {
  std::vector<fs::path> tried;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) tried.push_back(exe.parent_path() / "shaders");
  if (const char* env = std::getenv("PANCAKE_SOURCE_DIR"); env && *env) tried.push_back(fs::path(env) / "shaders");
#ifdef PANCAKE_SOURCE_DIR
  tried.push_back(fs::path(PANCAKE_SOURCE_DIR) / "shaders");
#endif
  for (const auto& dir : tried)
    if (fs::exists(dir / "floe.vert", ec)) return dir;
  std::string list;
  for (const auto& dir : tried) {
    list += ' ';
    list += dir.string();
  }
  throw std::runtime_error("renderer: no shaders/ folder with floe.vert found (looked in" + list + ")");
}

namespace {

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot read the shader");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Mesa writes "0:12(5): error: ..." and NVIDIA "0(12) : error ..."; both become "FILE:12: error: ..."
std::string format_log(const fs::path& file, const std::string& log) {
  static const std::regex mesa(R"(^\s*\d+:(\d+)\(\d+\):\s*(.*)$)");
  static const std::regex nvidia(R"(^\s*\d+\((\d+)\)\s*:\s*(.*)$)");
  std::string out;
  std::istringstream lines(log);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    std::smatch m;
    if (std::regex_match(line, m, mesa) || std::regex_match(line, m, nvidia))
      out += file.string() + ":" + m[1].str() + ": " + m[2].str() + "\n";
    else
      out += file.string() + ": " + line + "\n";
  }
  if (!out.empty() && out.back() == '\n') out.pop_back();
  return out;
}

GLuint compile_shader(const GlFunctions& gl, GLenum type, const fs::path& file) {
  const std::string source = read_text(file);
  const GLuint shader = gl.CreateShader(type);
  const char* text = source.c_str();
  const GLint length = static_cast<GLint>(source.size());
  gl.ShaderSource(shader, 1, &text, &length);
  gl.CompileShader(shader);
  GLint ok = 0;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint n = 0;
    gl.GetShaderiv(shader, GL_INFO_LOG_LENGTH, &n);
    std::string log(static_cast<std::size_t>(std::max(n, 1)), '\0');
    gl.GetShaderInfoLog(shader, n, nullptr, log.data());
    gl.DeleteShader(shader);
    log.resize(std::strlen(log.c_str()));
    throw std::runtime_error(format_log(file, log.empty() ? "compilation failed" : log));
  }
  return shader;
}

}  // namespace

unsigned compile_program(const GlContext& context, const fs::path& vertex_file, const fs::path& fragment_file) {
  const GlFunctions& gl = context.gl();
  const GLuint vs = compile_shader(gl, GL_VERTEX_SHADER, vertex_file);
  GLuint fs_ = 0;
  try {
    fs_ = compile_shader(gl, GL_FRAGMENT_SHADER, fragment_file);
  } catch (...) {
    gl.DeleteShader(vs);
    throw;
  }
  const GLuint program = gl.CreateProgram();
  gl.AttachShader(program, vs);
  gl.AttachShader(program, fs_);
  gl.LinkProgram(program);
  gl.DeleteShader(vs);
  gl.DeleteShader(fs_);
  GLint ok = 0;
  gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint n = 0;
    gl.GetProgramiv(program, GL_INFO_LOG_LENGTH, &n);
    std::string log(static_cast<std::size_t>(std::max(n, 1)), '\0');
    gl.GetProgramInfoLog(program, n, nullptr, log.data());
    gl.DeleteProgram(program);
    log.resize(std::strlen(log.c_str()));
    throw std::runtime_error(format_log(vertex_file.string() + " + " + fragment_file.filename().string(),
                                        "link: " + (log.empty() ? std::string("failed") : log)));
  }
  return program;
}

namespace {

using Mat4 = std::array<float, 16>;  // column-major
using V3 = std::array<double, 3>;

V3 sub(V3 a, V3 b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(V3 a, V3 b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 normalized(V3 a) {
  const double n = std::sqrt(dot(a, a));
  return n > 0 ? V3{a[0] / n, a[1] / n, a[2] / n} : V3{0, 0, 1};
}

// sphero-disk of core radius r1 and rim radius r2 (Minkowski sum of a disk and a sphere): a
// surface of revolution of flat faces joined by a half-torus, as (position, normal) vertices
// and triangle indices
struct Mesh {
  std::vector<float> vertices;  // x y z nx ny nz
  std::vector<unsigned> indices;
};

Mesh sphero_disk(double r1, double r2, int segments, int arc_steps) {
  struct P { double r, z, nr, nz; };
  std::vector<P> profile;
  profile.push_back({0, r2, 0, 1});
  for (int i = 0; i <= arc_steps; ++i) {
    const double phi = std::numbers::pi * (0.5 - static_cast<double>(i) / arc_steps);
    profile.push_back({r1 + r2 * std::cos(phi), r2 * std::sin(phi), std::cos(phi), std::sin(phi)});
  }
  profile.push_back({0, -r2, 0, -1});
  Mesh m;
  const int rings = static_cast<int>(profile.size());
  for (int s = 0; s <= segments; ++s) {
    const double a = 2 * std::numbers::pi * s / segments;
    const double c = std::cos(a), sn = std::sin(a);
    for (const P& p : profile) {
      const float v[6] = {float(p.r * c), float(p.r * sn), float(p.z), float(p.nr * c), float(p.nr * sn), float(p.nz)};
      m.vertices.insert(m.vertices.end(), v, v + 6);
    }
  }
  // the caps are fans about the axis: leave out the triangles with two corners on it
  for (int s = 0; s < segments; ++s)
    for (int k = 0; k + 1 < rings; ++k) {
      const unsigned a = unsigned(s * rings + k), b = unsigned((s + 1) * rings + k);
      if (profile[std::size_t(k)].r > 0) m.indices.insert(m.indices.end(), {a, b, a + 1});
      if (profile[std::size_t(k) + 1].r > 0) m.indices.insert(m.indices.end(), {a + 1, b, b + 1});
    }
  return m;
}

}  // namespace

struct Renderer::Impl {
  GlContext& context;
  const GlFunctions& gl;
  Scene scene;
  GLuint fbo_msaa = 0, fbo_resolve = 0;
  GLuint rb_color_msaa = 0, rb_depth_msaa = 0, rb_color = 0;
  GLuint prog_floe = 0, prog_surface = 0, prog_sky = 0;
  GLuint vao_empty = 0;
  struct LodMesh {
    GLuint vao = 0, vbo = 0, ibo = 0, instances = 0;
    GLsizei index_count = 0;
  } near_mesh, far_mesh;
  GLuint vao_water = 0, vbo_water = 0;
  GLuint vao_barrier = 0, vbo_barrier = 0;
  GLuint vao_bottom = 0, vbo_bottom = 0;
  GLsizei water_vertex_count = 0;
  std::vector<float> water_vertices;
  double floe_radius = 0.5;
  float color_min = 0.0f, color_max = 1.0f;
  std::vector<std::pair<double, const FloePose*>> visible;  // squared distance, floe
  std::vector<std::uint8_t> readback;                       // bottom row first, reused

  Impl(GlContext& c, const Scene& s) : context(c), gl(c.gl()), scene(s) {}

  void make_lod(LodMesh& lod, const Mesh& mesh) {
    gl.GenVertexArrays(1, &lod.vao);
    gl.BindVertexArray(lod.vao);
    gl.GenBuffers(1, &lod.vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, lod.vbo);
    gl.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.vertices.size() * sizeof(float)), mesh.vertices.data(), GL_STATIC_DRAW);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
    gl.EnableVertexAttribArray(0);
    gl.EnableVertexAttribArray(1);
    gl.GenBuffers(1, &lod.ibo);
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, lod.ibo);
    gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.indices.size() * sizeof(unsigned)), mesh.indices.data(), GL_STATIC_DRAW);
    lod.index_count = GLsizei(mesh.indices.size());
    gl.GenBuffers(1, &lod.instances);
    gl.BindBuffer(GL_ARRAY_BUFFER, lod.instances);
    const GLsizei stride = 8 * sizeof(float);
    gl.VertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
    gl.VertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(3 * sizeof(float)));
    gl.VertexAttribPointer(4, 1, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(7 * sizeof(float)));
    for (GLuint a = 2; a <= 4; ++a) {
      gl.EnableVertexAttribArray(a);
      gl.VertexAttribDivisor(a, 1);
    }
    gl.BindVertexArray(0);
  }

  void make_surface_vao(GLuint& vao, GLuint& vbo) {
    gl.GenVertexArrays(1, &vao);
    gl.BindVertexArray(vao);
    gl.GenBuffers(1, &vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
    gl.EnableVertexAttribArray(0);
    gl.EnableVertexAttribArray(1);
    gl.BindVertexArray(0);
  }
};

int default_msaa_samples(int width, int height) { return std::int64_t(width) * height < 1280 * 720 ? 4 : 0; }

Renderer::Renderer(GlContext& context, int width, int height, const Scene& scene, int msaa_samples,
                   const fs::path& shader_dir)
    : impl_(std::make_unique<Impl>(context, scene)), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width % 2 || height % 2)
    throw InputError("renderer: frame size " + std::to_string(width) + "x" + std::to_string(height) +
                     " must be positive and even");
  context.make_current();
  Impl& m = *impl_;
  const GlFunctions& gl = m.gl;
  m.prog_floe = compile_program(context, shader_dir / "floe.vert", shader_dir / "floe.frag");
  m.prog_surface = compile_program(context, shader_dir / "surface.vert", shader_dir / "surface.frag");
  m.prog_sky = compile_program(context, shader_dir / "sky.vert", shader_dir / "sky.frag");

  auto renderbuffer = [&](GLuint& rb, int samples, GLenum format) {
    gl.GenRenderbuffers(1, &rb);
    gl.BindRenderbuffer(GL_RENDERBUFFER, rb);
    if (samples > 0)
      gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, width, height);
    else
      gl.RenderbufferStorage(GL_RENDERBUFFER, format, width, height);
  };
  samples_ = msaa_samples < 0 ? default_msaa_samples(width, height) : msaa_samples;
  if (samples_ != 0 && samples_ != 2 && samples_ != 4 && samples_ != 8)
    throw InputError("renderer: " + std::to_string(samples_) + " MSAA samples: expected 0 (off), 2, 4 or 8");
  GLint max_samples = 0;
  gl.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (samples_ > max_samples)
    throw InputError("renderer: " + std::to_string(samples_) + " MSAA samples, but this OpenGL (" +
                     context.description() + ") has at most " + std::to_string(max_samples));
  // with MSAA: draw multisampled, resolve into a plain buffer; without: draw into the plain one
  renderbuffer(m.rb_color_msaa, samples_, GL_RGBA8);
  renderbuffer(m.rb_depth_msaa, samples_, GL_DEPTH_COMPONENT24);
  if (samples_ > 0) renderbuffer(m.rb_color, 0, GL_RGBA8);
  gl.GenFramebuffers(1, &m.fbo_msaa);
  gl.BindFramebuffer(GL_FRAMEBUFFER, m.fbo_msaa);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m.rb_color_msaa);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, m.rb_depth_msaa);
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("renderer: the drawing framebuffer is incomplete");
  if (samples_ > 0) {
    gl.GenFramebuffers(1, &m.fbo_resolve);
    gl.BindFramebuffer(GL_FRAMEBUFFER, m.fbo_resolve);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m.rb_color);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("renderer: the resolve framebuffer is incomplete");
  } else {
    m.fbo_resolve = m.fbo_msaa;
  }

  // floe mesh: d = 2 (R1 + R2), h = 2 R2
  const double r2 = 0.5 * scene.floes.thickness;
  const double r1 = std::max(0.0, 0.5 * scene.floes.diameter - r2);
  m.floe_radius = r1 + r2;
  m.color_min = float(-0.5 * scene.floes.thickness);
  m.color_max = float(6.0 * scene.floes.thickness);
  // near: a rounded rim (240 triangles); far (beyond 40 diameters, under about 30 pixels
  // across at 1280 wide): an octagonal prism (32 triangles), since the triangle count is what
  // llvmpipe pays for with thousands of floes
  m.make_lod(m.near_mesh, sphero_disk(r1, r2, 24, 4));
  m.make_lod(m.far_mesh, sphero_disk(r1, r2, 8, 1));
  gl.GenVertexArrays(1, &m.vao_empty);

  // barrier: a vertical wall at x = xb across the channel
  if (scene.barrier) {
    m.make_surface_vao(m.vao_barrier, m.vbo_barrier);
    const float xb = float(barrier_x(scene));
    const float w = float(scene.domain.width);
    const float top = float(scene.waves ? 0.5 * scene.waves->height + 1.5 : 1.5);
    const float q[] = {xb, 0, -3, -1, 0, 0, xb, w, -3, -1, 0, 0, xb, w, top, -1, 0, 0,
                       xb, 0, -3, -1, 0, 0, xb, w, top, -1, 0, 0, xb, 0, top, -1, 0, 0};
    gl.BufferData(GL_ARRAY_BUFFER, sizeof q, q, GL_STATIC_DRAW);
  }
  if (scene.water) {
    m.make_surface_vao(m.vao_water, m.vbo_water);
    // deep water: an opaque floor under the whole surface, so that the water reads as water
    // and not as sky seen through it
    m.make_surface_vao(m.vao_bottom, m.vbo_bottom);
    const float x0 = -100.0f, x1 = float(scene.domain.length) + 100.0f;
    const float y0 = -60.0f, y1 = float(scene.domain.width) + 60.0f;
    const float z = -float(scene.waves ? 0.5 * scene.waves->height : 0.0) - 4.0f;
    const float q[] = {x0, y0, z, 0, 0, 1, x1, y0, z, 0, 0, 1, x1, y1, z, 0, 0, 1,
                       x0, y0, z, 0, 0, 1, x1, y1, z, 0, 0, 1, x0, y1, z, 0, 0, 1};
    gl.BufferData(GL_ARRAY_BUFFER, sizeof q, q, GL_STATIC_DRAW);
  }
  gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
}

Renderer::~Renderer() {
  Impl& m = *impl_;
  const GlFunctions& gl = m.gl;
  m.context.make_current();
  for (auto* lod : {&m.near_mesh, &m.far_mesh}) {
    gl.DeleteVertexArrays(1, &lod->vao);
    const GLuint b[] = {lod->vbo, lod->ibo, lod->instances};
    gl.DeleteBuffers(3, b);
  }
  const GLuint vaos[] = {m.vao_empty, m.vao_water, m.vao_barrier, m.vao_bottom};
  gl.DeleteVertexArrays(4, vaos);
  const GLuint bufs[] = {m.vbo_water, m.vbo_barrier, m.vbo_bottom};
  gl.DeleteBuffers(3, bufs);
  for (GLuint p : {m.prog_floe, m.prog_surface, m.prog_sky}) gl.DeleteProgram(p);
  const GLuint fbos[] = {m.fbo_msaa, m.fbo_resolve};
  gl.DeleteFramebuffers(m.fbo_resolve == m.fbo_msaa ? 1 : 2, fbos);
  const GLuint rbs[] = {m.rb_color_msaa, m.rb_depth_msaa, m.rb_color};
  gl.DeleteRenderbuffers(3, rbs);
}

void Renderer::draw(const std::vector<FloePose>& floes, double t, const Camera& camera) {
  Impl& m = *impl_;
  const GlFunctions& gl = m.gl;
  m.context.make_current();
  const double aspect = double(width_) / double(height_);
  const auto vp = view_projection(camera, aspect, 0.1, 5000.0);
  Mat4 vpf;
  for (int i = 0; i < 16; ++i) vpf[i] = float(vp[i]);
  const V3 light = normalized({0.35, -0.55, 0.75});
  const float eye[3] = {float(camera.position[0]), float(camera.position[1]), float(camera.position[2])};

  gl.BindFramebuffer(GL_FRAMEBUFFER, m.fbo_msaa);
  gl.Viewport(0, 0, width_, height_);
  gl.Disable(GL_BLEND);
  gl.DepthMask(GL_TRUE);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  // sky: behind everything, no depth
  gl.Disable(GL_DEPTH_TEST);
  gl.UseProgram(m.prog_sky);
  gl.Uniform3f(gl.GetUniformLocation(m.prog_sky, "u_horizon"), horizon_rgb[0], horizon_rgb[1], horizon_rgb[2]);
  gl.Uniform3f(gl.GetUniformLocation(m.prog_sky, "u_zenith"), zenith_rgb[0], zenith_rgb[1], zenith_rgb[2]);
  gl.Uniform1f(gl.GetUniformLocation(m.prog_sky, "u_height"), float(height_));
  gl.BindVertexArray(m.vao_empty);
  gl.DrawArrays(GL_TRIANGLES, 0, 3);

  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);

  // floes: frustum culling against the clip planes (a bounding sphere each), two levels of detail
  std::vector<float> near_data, far_data;
  near_data.reserve(floes.size() * 8);
  stats_ = {};
  const double radius = m.floe_radius;
  const double lod_distance = 40.0 * (2.0 * radius);
  auto row = [&vp](int r) { return std::array<double, 4>{vp[r], vp[4 + r], vp[8 + r], vp[12 + r]}; };
  const auto r0 = row(0), r1 = row(1), r2 = row(2), r3 = row(3);
  std::array<std::array<double, 4>, 6> planes;
  for (int i = 0; i < 4; ++i) {
    planes[0][i] = r3[i] + r0[i];
    planes[1][i] = r3[i] - r0[i];
    planes[2][i] = r3[i] + r1[i];
    planes[3][i] = r3[i] - r1[i];
    planes[4][i] = r3[i] + r2[i];
    planes[5][i] = r3[i] - r2[i];
  }
  for (auto& p : planes) {
    const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (double& v : p) v /= n;
  }
  for (const FloePose& f : floes) {
    bool inside = true;
    for (const auto& p : planes)
      if (p[0] * f.x + p[1] * f.y + p[2] * f.z + p[3] < -radius) {
        inside = false;
        break;
      }
    if (!inside) {
      ++stats_.culled;
      continue;
    }
    const V3 d = sub({f.x, f.y, f.z}, camera.position);
    m.visible.push_back({dot(d, d), &f});
  }
  // front to back, so that the depth test rejects the hidden layers of a pile before they are
  // shaded (ties broken by input order: the same frame whatever the sort does with equal keys)
  std::sort(m.visible.begin(), m.visible.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : a.second < b.second;
  });
  for (const auto& [distance2, fp] : m.visible) {
    const FloePose& f = *fp;
    std::vector<float>& out = distance2 < lod_distance * lod_distance ? near_data : far_data;
    out.insert(out.end(), {float(f.x), float(f.y), float(f.z), float(f.qw), float(f.qx), float(f.qy), float(f.qz),
                           float(std::isnan(f.value) ? f.z : f.value)});
  }
  m.visible.clear();
  stats_.drawn_near = near_data.size() / 8;
  stats_.drawn_far = far_data.size() / 8;

  gl.UseProgram(m.prog_floe);
  gl.UniformMatrix4fv(gl.GetUniformLocation(m.prog_floe, "u_view_proj"), 1, GL_FALSE, vpf.data());
  gl.Uniform2f(gl.GetUniformLocation(m.prog_floe, "u_range"), m.color_min, m.color_max);
  gl.Uniform3f(gl.GetUniformLocation(m.prog_floe, "u_light_dir"), float(light[0]), float(light[1]), float(light[2]));
  gl.Uniform3f(gl.GetUniformLocation(m.prog_floe, "u_eye"), eye[0], eye[1], eye[2]);
  for (auto [lod, data] : {std::pair{&m.near_mesh, &near_data}, std::pair{&m.far_mesh, &far_data}}) {
    if (data->empty()) continue;
    gl.BindVertexArray(lod->vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, lod->instances);
    gl.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(data->size() * sizeof(float)), data->data(), GL_STREAM_DRAW);
    gl.DrawElementsInstanced(GL_TRIANGLES, lod->index_count, GL_UNSIGNED_INT, nullptr, GLsizei(data->size() / 8));
  }

  gl.UseProgram(m.prog_surface);
  gl.UniformMatrix4fv(gl.GetUniformLocation(m.prog_surface, "u_view_proj"), 1, GL_FALSE, vpf.data());
  gl.Uniform3f(gl.GetUniformLocation(m.prog_surface, "u_light_dir"), float(light[0]), float(light[1]), float(light[2]));
  gl.Uniform3f(gl.GetUniformLocation(m.prog_surface, "u_eye"), eye[0], eye[1], eye[2]);
  const GLint color_loc = gl.GetUniformLocation(m.prog_surface, "u_color");
  const GLint shine_loc = gl.GetUniformLocation(m.prog_surface, "u_shininess");
  if (m.vao_barrier) {
    gl.Uniform4f(color_loc, 0.55f, 0.52f, 0.50f, 1.0f);
    gl.Uniform1f(shine_loc, 0.0f);
    gl.BindVertexArray(m.vao_barrier);
    gl.DrawArrays(GL_TRIANGLES, 0, 6);
  }
  if (m.vao_bottom) {
    gl.Uniform4f(color_loc, 0.02f, 0.09f, 0.16f, 1.0f);
    gl.Uniform1f(shine_loc, 0.0f);
    gl.BindVertexArray(m.vao_bottom);
    gl.DrawArrays(GL_TRIANGLES, 0, 6);
  }

  // water: a strip along x displaced by the simulation's own eta(x, t) (plane wave: constant in
  // y), drawn last, semi-transparent, so that the submerged part of a floe reads as under water
  if (m.vao_water) {
    Wave wave;
    if (m.scene.waves) {
      wave.height = m.scene.waves->height;
      wave.length = m.scene.waves->length;
      wave.g = m.scene.gravity ? m.scene.gravity->g : 9.81;
    }
    const double x0 = -100.0, x1 = m.scene.domain.length + 100.0;
    const double y0 = -60.0, y1 = m.scene.domain.width + 60.0;
    // 48 segments a wavelength: the chord sags at most H/2 (1 - cos(pi/48)), 4 mm for the
    // paper's waves, well under a floe's thickness; calm water is one quad
    const int n = wave.height > 0 ? int(std::ceil((x1 - x0) / (wave.length / 48.0))) : 1;
    const double dx = (x1 - x0) / n;
    auto& v = m.water_vertices;
    v.clear();
    v.reserve(std::size_t(n) * 36);
    for (int i = 0; i < n; ++i) {
      const double xa = x0 + i * dx, xc = std::min(x1, xa + dx);
      const float za = float(wave.elevation(xa, t)), zc = float(wave.elevation(xc, t));
      const V3 na = normalized({-wave.slope(xa, t), 0, 1}), nc = normalized({-wave.slope(xc, t), 0, 1});
      const float a0[6] = {float(xa), float(y0), za, float(na[0]), 0, float(na[2])};
      const float a1[6] = {float(xa), float(y1), za, float(na[0]), 0, float(na[2])};
      const float c0[6] = {float(xc), float(y0), zc, float(nc[0]), 0, float(nc[2])};
      const float c1[6] = {float(xc), float(y1), zc, float(nc[0]), 0, float(nc[2])};
      for (const float* p : {a0, c0, c1, a0, c1, a1}) v.insert(v.end(), p, p + 6);
    }
    m.water_vertex_count = GLsizei(v.size() / 6);
    gl.Enable(GL_BLEND);
    gl.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    gl.DepthMask(GL_FALSE);
    gl.Uniform4f(color_loc, 0.12f, 0.32f, 0.45f, 0.55f);
    gl.Uniform1f(shine_loc, 64.0f);
    gl.BindVertexArray(m.vao_water);
    gl.BindBuffer(GL_ARRAY_BUFFER, m.vbo_water);
    gl.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(float)), v.data(), GL_STREAM_DRAW);
    gl.DrawArrays(GL_TRIANGLES, 0, m.water_vertex_count);
    gl.DepthMask(GL_TRUE);
    gl.Disable(GL_BLEND);
  }
  gl.BindVertexArray(0);

  // resolve the multisampled frame
  if (samples_ > 0) {
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo_msaa);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, m.fbo_resolve);
    gl.BlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  if (const GLenum e = gl.GetError(); e != GL_NO_ERROR)
    throw std::runtime_error("renderer: OpenGL error " + std::to_string(e) + " while drawing");
}

void Renderer::set_color_range(double min, double max) {
  if (!(max > min)) throw std::invalid_argument("renderer: the colour range must have max > min");
  impl_->color_min = float(min);
  impl_->color_max = float(max);
}

void Renderer::finish() {
  impl_->context.make_current();
  impl_->gl.Finish();
}

Image Renderer::read_pixels() {
  Impl& m = *impl_;
  const GlFunctions& gl = m.gl;
  m.context.make_current();
  Image img;
  img.width = width_;
  img.height = height_;
  const std::size_t row = std::size_t(width_) * 4;
  std::vector<std::uint8_t>& bottom_up = m.readback;
  bottom_up.resize(row * std::size_t(height_));
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo_resolve);
  gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  img.rgba.resize(bottom_up.size());
  for (int y = 0; y < height_; ++y)
    std::copy_n(bottom_up.data() + std::size_t(height_ - 1 - y) * row, row, img.rgba.data() + std::size_t(y) * row);
  return img;
}

}  // namespace pancake::render
