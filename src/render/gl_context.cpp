#include "render/gl_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdlib>
#include <stdexcept>

#include "core/errors.hpp"
#include "render/gl_functions.hpp"

namespace pancake::render {

// defined in gl_osmesa.cpp, which alone sees OSMesa's headers (they bring GL/gl.h, which must
// not meet GL/glcorearb.h in one translation unit)
std::unique_ptr<GlContext> create_osmesa_context();

const char* to_string(GlBackend b) { return b == GlBackend::egl ? "egl" : "osmesa"; }

GlBackend parse_gl_backend(std::string_view name) {
  if (name == "osmesa") return GlBackend::osmesa;
  if (name == "egl") return GlBackend::egl;
  throw InputError("unknown GL backend '" + std::string(name) + "': use osmesa or egl");
}

GlBackend default_gl_backend() {
  const char* env = std::getenv("PANCAKE_GL");
  if (env == nullptr || *env == '\0') return GlBackend::osmesa;
  try {
    return parse_gl_backend(env);
  } catch (const InputError& e) {
    throw InputError(std::string("PANCAKE_GL: ") + e.what());
  }
}

GlContext::GlContext() : gl_(std::make_unique<GlFunctions>()) {}
GlContext::~GlContext() = default;

void GlContext::load_functions() {
#define PANCAKE_GL_LOAD(type, name)                                                   \
  gl_->name = reinterpret_cast<type>(proc_address("gl" #name));                       \
  if (gl_->name == nullptr)                                                           \
    throw std::runtime_error(std::string(to_string(backend())) +                      \
                             ": OpenGL function gl" #name " is not available");
  PANCAKE_GL_FUNCTIONS(PANCAKE_GL_LOAD)
#undef PANCAKE_GL_LOAD
}

std::string GlContext::description() const {
  auto str = [this](GLenum what) {
    const GLubyte* s = gl_->GetString(what);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return str(GL_RENDERER) + ", " + str(GL_VERSION);
}

namespace {

std::string egl_error_text() {
  const EGLint e = eglGetError();
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04X", static_cast<unsigned>(e));
  return buf;
}

class EglContext final : public GlContext {
 public:
  EglContext() {
    auto get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (get_platform_display == nullptr)
      throw std::runtime_error("egl: eglGetPlatformDisplayEXT is not available");
    display_ = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display_ == EGL_NO_DISPLAY)
      throw std::runtime_error("egl: no surfaceless display (EGL_MESA_platform_surfaceless): " +
                               egl_error_text());
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor))
      throw std::runtime_error("egl: eglInitialize failed: " + egl_error_text());
    if (!eglBindAPI(EGL_OPENGL_API)) fail("eglBindAPI(EGL_OPENGL_API) failed");

    const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                                     EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint n = 0;
    if (!eglChooseConfig(display_, config_attribs, &config, 1, &n) || n < 1)
      config = nullptr;  // EGL_KHR_no_config_context: we never draw to a surface
    const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                      EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attribs);
    if (context_ == EGL_NO_CONTEXT) fail("cannot create an OpenGL 4.5 core context");
    make_current();
    load_functions();
  }
  ~EglContext() override {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }
  GlBackend backend() const override { return GlBackend::egl; }
  void* proc_address(const char* name) const override {
    return reinterpret_cast<void*>(eglGetProcAddress(name));
  }
  void make_current() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      fail("eglMakeCurrent without a surface failed");
  }

 private:
  [[noreturn]] void fail(const std::string& what) {
    const std::string text = "egl: " + what + ": " + egl_error_text();
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    eglTerminate(display_);
    throw std::runtime_error(text);
  }
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace

std::unique_ptr<GlContext> create_gl_context(GlBackend backend) {
  if (backend == GlBackend::egl) return std::make_unique<EglContext>();
  return create_osmesa_context();
}

}  // namespace pancake::render
