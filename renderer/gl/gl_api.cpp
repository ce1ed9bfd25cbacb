#include "renderer/gl/gl_api.h"

#include <string>

#include "renderer/core/error.h"
#include "renderer/gl/platform.h"

namespace tpps::gl {

GlApi load_gl_api(const Platform& platform) {
  GlApi api;
#define TPPS_GL_LOAD(type, name)                                                      \
  api.name = reinterpret_cast<type>(platform.get_proc_address("gl" #name));          \
  if (!api.name) throw InternalError("GL entry point gl" #name " is not available on " + \
                                     to_string(platform.kind()));
  TPPS_GL_FUNCTIONS(TPPS_GL_LOAD)
#undef TPPS_GL_LOAD
  return api;
}

}  // namespace tpps::gl
