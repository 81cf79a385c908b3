#include "render/gl_context.h"

#include <GL/osmesa.h>

#include <stdexcept>

namespace gaitopt::render {

GlContext::GlContext(int width, int height) : buffer_(static_cast<size_t>(width) * height * 4) {
  OSMesaContext context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!context) throw std::runtime_error("OSMesa: cannot create an OpenGL context");
  if (!OSMesaMakeCurrent(context, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(context);
    throw std::runtime_error("OSMesa: cannot make the context current");
  }
  context_ = context;
}

GlContext::~GlContext() {
  OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

}  // namespace gaitopt::render
