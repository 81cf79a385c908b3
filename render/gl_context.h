// Private: an OSMesa OpenGL context, current for its lifetime. MuJoCo's renderer only needs some
// current context; it draws into its own off-screen framebuffer.
#ifndef GAITOPT_RENDER_GL_CONTEXT_H_
#define GAITOPT_RENDER_GL_CONTEXT_H_

#include <vector>

namespace gaitopt::render {

class GlContext {
 public:
  // Creates a software (llvmpipe) context with a width x height RGBA default framebuffer and makes
  // it current; throws std::runtime_error if OSMesa cannot.
  GlContext(int width, int height);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

 private:
  void* context_ = nullptr;  // OSMesaContext
  std::vector<unsigned char> buffer_;
};

}  // namespace gaitopt::render

#endif  // GAITOPT_RENDER_GL_CONTEXT_H_
