#pragma once
// Frame: the float buffers a draw reads back (RGBA per pixel per channel group).
#include <cstdint>
#include <string>
#include <vector>

namespace tpps {

/// Read-back results; a group is empty unless its bit was in RenderPlan::outputs.
/// Rows start at the top for images (RenderPlan::flip_rows), in GL order otherwise.
/// Colour comes in one of three widths: color8 (PNG), color16 (EXR) or color (floats).
struct Frame {
  int width = 0, height = 0;
  std::vector<float> color;   // R, G, B, A
  std::vector<unsigned char> color8;  // R, G, B, A as encode_png writes them (kOutColor8)
  std::vector<std::uint16_t> color16; // R, G, B, A as IEEE half floats (kOutColorHalf)
  std::vector<float> z;       // Z alone, one per pixel (kOutZ)
  std::vector<float> depth;   // Z, t_in, t_out, solid (-1 miss)
  std::vector<float> normal;  // N.x, N.y, N.z, iterations
  std::vector<float> entry;   // u, v, w, face (-1 miss)
  std::vector<float> exit;    // u, v, w, face
  std::vector<float> more;    // 8 per pixel: out1, in2, out2, in3, out3, in4, out4, count
};

/// Creating a GL context, by step (ms): EGL display (client extensions, devices, the
/// display handle), eglInitialize (loads the driver), eglCreateContext, the first
/// make-current with the first GL call, then the driver's own set-up (entry points, objects).
/// The steps an OSMesa context has no name for stay 0.
struct ContextTimes {
  double total_ms = 0.0;  // create_platform plus the driver's set-up
  double display_ms = 0.0, initialize_ms = 0.0, create_ms = 0.0, make_current_ms = 0.0, driver_ms = 0.0;
};

/// How long each stage took, for --stats, headers and metrics.
struct DrawStats {
  double compile_ms = 0.0;   // 0 on an in-memory program-cache hit
  double validate_ms = 0.0;  // glslang, beside the driver's compile (0: the persistent cache vouched)
  double render_ms = 0.0;    // wall time of the tiles (glFinish after each)
  double gpu_ms = 0.0;       // GL timestamps around the draws
  double readback_ms = 0.0;
  long long shaded_pixels = 0;  // pixels the fragment program ran for (the screen footprint)
  /// Fragment-program invocations the driver counted over the draws (GL_FRAGMENT_SHADER_
  /// INVOCATIONS; llvmpipe counts the lanes of the 4x4 blocks it shades, so partly covered
  /// blocks count whole): a measure of fragment work that the machine's load does not move.
  /// -1 where the driver has no such query.
  long long fragment_invocations = -1;
  bool cache_hit = false;    // the program (every program of the draw) was in this context's memory cache
  int programs_added = 0;    // programs this draw added to the context (compiled or loaded from disk)
  std::string program_source;  // "memory", "disk" (persistent cache: program binary) or "compiled"
  std::string renderer;      // GL_RENDERER
  std::string backend;       // egl-device, egl-surfaceless, osmesa
  ContextTimes context;      // the first draw on a new context carries its creation; else zeros
};

}  // namespace tpps
