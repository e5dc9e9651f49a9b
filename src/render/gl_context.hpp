// A headless OpenGL 4.5 core context behind a small interface, with two backends chosen at run
// time: OSMesa (Debian 12's Mesa 22.3, llvmpipe) and EGL surfaceless (Mesa's
// EGL_MESA_platform_surfaceless, also the way to a GPU). Nothing is drawn to a window: the
// renderer draws into its own framebuffer object, so the context needs no surface.
//
// GL functions are loaded through the backend's own GetProcAddress into a table (gl_functions.hpp),
// never called directly, so the link order between libGL, libEGL and libOSMesa cannot matter.
#pragma once

#include <memory>
#include <string>
#include <string_view>

namespace pancake::render {

struct GlFunctions;

enum class GlBackend { osmesa, egl };

const char* to_string(GlBackend b);
// "osmesa" | "egl"; anything else is a pancake::InputError naming the accepted values
GlBackend parse_gl_backend(std::string_view name);
// the environment variable PANCAKE_GL when set (checked like parse_gl_backend), else osmesa
GlBackend default_gl_backend();

class GlContext {
 public:
  virtual ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  virtual GlBackend backend() const = 0;
  // the function through the backend's GetProcAddress; nullptr when it has none
  virtual void* proc_address(const char* name) const = 0;
  // makes this context current on the calling thread
  virtual void make_current() = 0;

  const GlFunctions& gl() const { return *gl_; }
  // GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) Mesa 22.3.6"
  std::string description() const;

 protected:
  GlContext();
  // fills the function table; a backend calls it once its context is current.
  // Throws std::runtime_error naming the first function that could not be loaded.
  void load_functions();

 private:
  std::unique_ptr<GlFunctions> gl_;
};

// creates and makes current an OpenGL 4.5 core context; std::runtime_error saying what failed
std::unique_ptr<GlContext> create_gl_context(GlBackend backend);

}  // namespace pancake::render
