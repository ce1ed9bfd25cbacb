#pragma once
// The GL render device shared by the GPU tests of one test binary (creating a context costs
// ~0.1 s; one per binary keeps the suite quick).
#include "renderer/gl/render_device.h"

namespace tpps::testing {

inline RenderDevice& device() {
  static RenderDevice d(gl::PlatformOptions{});
  return d;
}

}  // namespace tpps::testing
