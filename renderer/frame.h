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

/// How long each stage took, for --stats, headers and metrics.
struct DrawStats {
  double compile_ms = 0.0;   // 0 on a program-cache hit
  double render_ms = 0.0;    // wall time of the tiles (glFinish after each)
  double gpu_ms = 0.0;       // GL timestamps around the draws
  double readback_ms = 0.0;
  long long shaded_pixels = 0;  // pixels the fragment program ran for (the screen footprint)
  bool cache_hit = false;
  std::string renderer;      // GL_RENDERER
  std::string backend;       // egl-device, egl-surfaceless, osmesa
};

}  // namespace tpps
