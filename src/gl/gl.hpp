// The OpenGL 4.5 core functions cardan uses, loaded at run time from the current context's
// get-proc-address (eglGetProcAddress or OSMesaGetProcAddress, gl/context.hpp). Calls read
// gl::Clear(...), gl::DrawArrays(...).
// Prototypes come from the Khronos glcorearb.h, without GL_GLEXT_PROTOTYPES, so nothing here
// links against a GL library and no global gl* symbol is declared.
#pragma once

#include <stdexcept>
#include <string>

#include <GL/glcorearb.h>

namespace cardan::gl {

// X(type, Name): the function glName of type PFNGL<NAME>PROC.
#define CARDAN_GL_FUNCTIONS(X)                                             \
  X(PFNGLGETSTRINGPROC, GetString)                                         \
  X(PFNGLGETINTEGERVPROC, GetIntegerv)                                     \
  X(PFNGLGETERRORPROC, GetError)                                           \
  X(PFNGLVIEWPORTPROC, Viewport)                                           \
  X(PFNGLSCISSORPROC, Scissor)                                             \
  X(PFNGLCLEARPROC, Clear)                                                 \
  X(PFNGLCLEARCOLORPROC, ClearColor)                                       \
  X(PFNGLCLEARDEPTHPROC, ClearDepth)                                       \
  X(PFNGLENABLEPROC, Enable)                                               \
  X(PFNGLDISABLEPROC, Disable)                                             \
  X(PFNGLDEPTHFUNCPROC, DepthFunc)                                         \
  X(PFNGLDEPTHMASKPROC, DepthMask)                                         \
  X(PFNGLCOLORMASKPROC, ColorMask)                                         \
  X(PFNGLBLENDFUNCPROC, BlendFunc)                                         \
  X(PFNGLBLENDFUNCSEPARATEPROC, BlendFuncSeparate)                         \
  X(PFNGLBLENDEQUATIONPROC, BlendEquation)                                 \
  X(PFNGLCULLFACEPROC, CullFace)                                           \
  X(PFNGLLINEWIDTHPROC, LineWidth)                                         \
  X(PFNGLPOLYGONOFFSETPROC, PolygonOffset)                                 \
  X(PFNGLPIXELSTOREIPROC, PixelStorei)                                     \
  X(PFNGLREADPIXELSPROC, ReadPixels)                                       \
  X(PFNGLREADBUFFERPROC, ReadBuffer)                                       \
  X(PFNGLDRAWBUFFERSPROC, DrawBuffers)                                     \
  X(PFNGLFINISHPROC, Finish)                                               \
  X(PFNGLFLUSHPROC, Flush)                                                 \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                             \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                       \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                             \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)             \
  X(PFNGLFRAMEBUFFERTEXTURE2DPROC, FramebufferTexture2D)                   \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)               \
  X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer)                             \
  X(PFNGLCOPYIMAGESUBDATAPROC, CopyImageSubData)                           \
  X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                           \
  X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                     \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                           \
  X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)                     \
  X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, RenderbufferStorageMultisample) \
  X(PFNGLGETINTERNALFORMATIVPROC, GetInternalformativ)                     \
  X(PFNGLCREATESHADERPROC, CreateShader)                                   \
  X(PFNGLDELETESHADERPROC, DeleteShader)                                   \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                                   \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                                 \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                                     \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                           \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                 \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                 \
  X(PFNGLATTACHSHADERPROC, AttachShader)                                   \
  X(PFNGLDETACHSHADERPROC, DetachShader)                                   \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                                     \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                   \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                         \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                                       \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                       \
  X(PFNGLUNIFORM1IPROC, Uniform1i)                                         \
  X(PFNGLUNIFORM1FPROC, Uniform1f)                                         \
  X(PFNGLUNIFORM2FPROC, Uniform2f)                                         \
  X(PFNGLUNIFORM3FPROC, Uniform3f)                                         \
  X(PFNGLUNIFORM4FPROC, Uniform4f)                                         \
  X(PFNGLUNIFORM3FVPROC, Uniform3fv)                                       \
  X(PFNGLUNIFORM4FVPROC, Uniform4fv)                                       \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                           \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                             \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                       \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                             \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                                       \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                 \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                                       \
  X(PFNGLBUFFERDATAPROC, BufferData)                                       \
  X(PFNGLBUFFERSUBDATAPROC, BufferSubData)                                 \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                     \
  X(PFNGLVERTEXATTRIBIPOINTERPROC, VertexAttribIPointer)                   \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)             \
  X(PFNGLVERTEXATTRIBDIVISORPROC, VertexAttribDivisor)                     \
  X(PFNGLDRAWARRAYSPROC, DrawArrays)                                       \
  X(PFNGLDRAWARRAYSINSTANCEDPROC, DrawArraysInstanced)                     \
  X(PFNGLDRAWELEMENTSPROC, DrawElements)                                   \
  X(PFNGLDRAWELEMENTSINSTANCEDPROC, DrawElementsInstanced)                 \
  X(PFNGLGENTEXTURESPROC, GenTextures)                                     \
  X(PFNGLDELETETEXTURESPROC, DeleteTextures)                               \
  X(PFNGLBINDTEXTUREPROC, BindTexture)                                     \
  X(PFNGLACTIVETEXTUREPROC, ActiveTexture)                                 \
  X(PFNGLTEXIMAGE2DPROC, TexImage2D)                                       \
  X(PFNGLTEXSUBIMAGE2DPROC, TexSubImage2D)                                 \
  X(PFNGLTEXPARAMETERIPROC, TexParameteri)

#define CARDAN_GL_DECLARE(type, name) extern type name;
CARDAN_GL_FUNCTIONS(CARDAN_GL_DECLARE)
#undef CARDAN_GL_DECLARE

class GlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using ProcAddress = void (*)();
using GetProcAddress = ProcAddress (*)(const char* name);

// Fills every function pointer above from `get`; throws GlError naming the first one missing.
void load_functions(GetProcAddress get);

// Throws GlError with `what` and the GL error name when glGetError reports one.
void check_error(const char* what);

}  // namespace cardan::gl
