#pragma once
// The GL entry points the renderer uses, fetched with OSMesaGetProcAddress. Only libOSMesa is
// linked: a second libGL (glvnd) would silently receive calls meant for the OSMesa context.
// Internal to render/.
#define GL_GLEXT_PROTOTYPES  // prototypes only give us the function types via decltype
#include <GL/osmesa.h>

namespace sixpack::render {

// clang-format off
#define SIXPACK_GL_FUNCTIONS(X) \
  X(ActiveTexture) X(AttachShader) X(BindBuffer) X(BindFramebuffer) X(BindRenderbuffer) \
  X(BindTexture) X(BindVertexArray) X(BufferData) X(CheckFramebufferStatus) X(ClearBufferfv) \
  X(ClearBufferuiv) X(CompileShader) X(CreateProgram) X(CreateShader) X(DeleteBuffers) \
  X(DeleteFramebuffers) X(DeleteProgram) X(DeleteRenderbuffers) X(DeleteShader) \
  X(DeleteTextures) X(DeleteVertexArrays) X(Disable) X(DrawBuffers) X(DrawElements) X(Enable) \
  X(EnableVertexAttribArray) X(FramebufferRenderbuffer) X(FrontFace) X(GenBuffers) \
  X(GenFramebuffers) X(GenRenderbuffers) X(GenTextures) X(GenVertexArrays) X(GenerateMipmap) \
  X(GetError) X(GetProgramInfoLog) X(GetProgramiv) X(GetShaderInfoLog) X(GetShaderiv) \
  X(GetUniformLocation) X(LinkProgram) X(PixelStorei) X(ReadBuffer) X(ReadPixels) \
  X(RenderbufferStorage) X(ShaderSource) X(TexImage2D) X(TexParameteri) X(Uniform1f) \
  X(Uniform1i) X(Uniform1ui) X(Uniform3fv) X(UniformMatrix3fv) X(UniformMatrix4fv) \
  X(UseProgram) X(VertexAttribPointer) X(Viewport)
// clang-format on

struct GlFunctions {
#define SIXPACK_GL_MEMBER(name) decltype(&::gl##name) name = nullptr;
  SIXPACK_GL_FUNCTIONS(SIXPACK_GL_MEMBER)
#undef SIXPACK_GL_MEMBER
};

// Fills every entry; throws core::Error naming the first function OSMesa cannot provide.
GlFunctions load_gl_functions();

}  // namespace sixpack::render
