// The OSMesa backend: an OpenGL 4.5 core context on Mesa's llvmpipe, made current on a 1x1
// buffer that is never drawn to (the renderer draws into its own framebuffer object).
#include <GL/osmesa.h>

#include <stdexcept>

#include "render/gl_context.hpp"

namespace pancake::render {

namespace {

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext() {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                           OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, 4, OSMESA_CONTEXT_MINOR_VERSION, 5, 0};
    context_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (context_ == nullptr)
      throw std::runtime_error("osmesa: cannot create an OpenGL 4.5 core context (OSMesaCreateContextAttribs)");
    make_current();
    load_functions();
  }
  ~OsMesaContext() override { OSMesaDestroyContext(context_); }
  GlBackend backend() const override { return GlBackend::osmesa; }
  void* proc_address(const char* name) const override {
    return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
  }
  void make_current() override {
    if (!OSMesaMakeCurrent(context_, buffer_, GL_UNSIGNED_BYTE, 1, 1)) {
      OSMesaDestroyContext(context_);
      context_ = nullptr;
      throw std::runtime_error("osmesa: OSMesaMakeCurrent failed");
    }
  }

 private:
  OSMesaContext context_ = nullptr;
  unsigned char buffer_[4] = {0, 0, 0, 0};
};

}  // namespace

std::unique_ptr<GlContext> create_osmesa_context() { return std::make_unique<OsMesaContext>(); }

}  // namespace pancake::render
