#pragma once
// The GL entry points the driver uses, resolved per context through the platform's
// get_proc_address (never linked directly: libOSMesa and libOpenGL export the same names).
#include <GL/glcorearb.h>

namespace tpps::gl {

class Platform;

#define TPPS_GL_FUNCTIONS(X)                                                                 \
  X(PFNGLGETSTRINGPROC, GetString) X(PFNGLGETERRORPROC, GetError)                            \
  X(PFNGLGETINTEGERVPROC, GetIntegerv) X(PFNGLCREATESHADERPROC, CreateShader)                \
  X(PFNGLSHADERSOURCEPROC, ShaderSource) X(PFNGLCOMPILESHADERPROC, CompileShader)            \
  X(PFNGLGETSHADERIVPROC, GetShaderiv) X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)        \
  X(PFNGLDELETESHADERPROC, DeleteShader) X(PFNGLCREATEPROGRAMPROC, CreateProgram)            \
  X(PFNGLATTACHSHADERPROC, AttachShader) X(PFNGLLINKPROGRAMPROC, LinkProgram)                \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv) X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)    \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram) X(PFNGLUSEPROGRAMPROC, UseProgram)                \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation) X(PFNGLUNIFORM1IVPROC, Uniform1iv)      \
  X(PFNGLUNIFORM2IVPROC, Uniform2iv) X(PFNGLUNIFORM3IVPROC, Uniform3iv)                      \
  X(PFNGLUNIFORM4IVPROC, Uniform4iv) X(PFNGLUNIFORM1FVPROC, Uniform1fv)                      \
  X(PFNGLUNIFORM2FVPROC, Uniform2fv) X(PFNGLUNIFORM3FVPROC, Uniform3fv)                      \
  X(PFNGLUNIFORM4FVPROC, Uniform4fv) X(PFNGLUNIFORM1IPROC, Uniform1i)                        \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays) X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)  \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                                         \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers) X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)  \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                                         \
  X(PFNGLFRAMEBUFFERTEXTURE2DPROC, FramebufferTexture2D)                                     \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)                                 \
  X(PFNGLDRAWBUFFERSPROC, DrawBuffers) X(PFNGLREADBUFFERPROC, ReadBuffer)                    \
  X(PFNGLGENTEXTURESPROC, GenTextures) X(PFNGLBINDTEXTUREPROC, BindTexture)                  \
  X(PFNGLDELETETEXTURESPROC, DeleteTextures) X(PFNGLTEXIMAGE2DPROC, TexImage2D)              \
  X(PFNGLTEXPARAMETERIPROC, TexParameteri) X(PFNGLACTIVETEXTUREPROC, ActiveTexture)          \
  X(PFNGLVIEWPORTPROC, Viewport) X(PFNGLSCISSORPROC, Scissor) X(PFNGLENABLEPROC, Enable)     \
  X(PFNGLDISABLEPROC, Disable) X(PFNGLDRAWARRAYSPROC, DrawArrays) X(PFNGLFINISHPROC, Finish) \
  X(PFNGLREADPIXELSPROC, ReadPixels) X(PFNGLPIXELSTOREIPROC, PixelStorei)                    \
  X(PFNGLGENQUERIESPROC, GenQueries) X(PFNGLDELETEQUERIESPROC, DeleteQueries)                \
  X(PFNGLBEGINQUERYPROC, BeginQuery) X(PFNGLENDQUERYPROC, EndQuery)                          \
  X(PFNGLGETQUERYOBJECTUI64VPROC, GetQueryObjectui64v) X(PFNGLQUERYCOUNTERPROC, QueryCounter)  \
  X(PFNGLDEPTHFUNCPROC, DepthFunc) X(PFNGLDEPTHMASKPROC, DepthMask)                          \
  X(PFNGLCLEARBUFFERFVPROC, ClearBufferfv) X(PFNGLCOLORMASKIPROC, ColorMaski)                \
  X(PFNGLSTENCILFUNCPROC, StencilFunc) X(PFNGLSTENCILOPPROC, StencilOp)                      \
  X(PFNGLCLEARBUFFERFIPROC, ClearBufferfi) X(PFNGLFLUSHPROC, Flush)                          \
  X(PFNGLUNIFORM1DVPROC, Uniform1dv) X(PFNGLUNIFORM2DVPROC, Uniform2dv)                      \
  X(PFNGLUNIFORM3DVPROC, Uniform3dv) X(PFNGLUNIFORM4DVPROC, Uniform4dv)                      \
  X(PFNGLGETPROGRAMBINARYPROC, GetProgramBinary) X(PFNGLPROGRAMBINARYPROC, ProgramBinary)    \
  X(PFNGLPROGRAMPARAMETERIPROC, ProgramParameteri)

/// Function table for one context. Members are named like GL without the `gl` prefix.
struct GlApi {
#define TPPS_GL_MEMBER(type, name) type name = nullptr;
  TPPS_GL_FUNCTIONS(TPPS_GL_MEMBER)
#undef TPPS_GL_MEMBER
};

/// Resolves every entry point; throws tpps::InternalError naming the first one missing.
GlApi load_gl_api(const Platform& platform);

}  // namespace tpps::gl
