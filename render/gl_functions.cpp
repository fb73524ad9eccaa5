#include "render/gl_functions.h"

#include "core/errors.h"

namespace sixpack::render {

GlFunctions load_gl_functions() {
  GlFunctions gl;
#define SIXPACK_GL_LOAD(name)                                                      \
  gl.name = reinterpret_cast<decltype(gl.name)>(OSMesaGetProcAddress("gl" #name)); \
  core::check(gl.name != nullptr, "OSMesaGetProcAddress: no entry point for gl{}", #name);
  SIXPACK_GL_FUNCTIONS(SIXPACK_GL_LOAD)
#undef SIXPACK_GL_LOAD
  return gl;
}

}  // namespace sixpack::render
