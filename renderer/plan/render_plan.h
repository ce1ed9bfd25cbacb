#pragma once
// RenderPlan: everything derived once per request on the CPU — program source (the cache
// key), uniform values, target size, and (intersect mode) the segments to trace.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "renderer/geometry/camera.h"
#include "renderer/resolve/resolved_scene.h"
#include "renderer/scene/scene.h"
#include "renderer/geometry/screen_footprint.h"
#include "renderer/core/stop_token.h"

namespace tpps {

/// A uniform by name: `count` elements of `components` floats (or ints) each.
struct UniformValue {
  std::string name;
  bool is_int = false;
  bool is_double = false;  // fp64 uniforms (dvec*), from `doubles`
  int components = 1;  // 1..4
  std::vector<float> floats;
  std::vector<int> ints;
  std::vector<double> doubles;
};

/// Vertices first .. first + count − 1 of one draw call.
struct VertexRange {
  int first = 0, count = 0;
};

/// The vertex ranges of a solid's face grids: `per_face` vertices per face (faces 0..5 in
/// order), each run of faces that are not `skipped` one range. raster-newton and tessellate
/// skip the faces that collapse to an edge or a point (FaceAnalysis::face_degenerate, which
/// the CPU reference skips too): they hold no root, and raster-newton's growth would cover
/// their whole image (every chord triangle degenerate, so every edge a fold) with fragments
/// whose polish fails.
std::vector<VertexRange> face_grid_ranges(int per_face, const bool (&skipped)[6]);

/// Which read-back channels a caller needs; the program variant writes no more than these
/// (WANT_NORMAL, WANT_PARAMS, WRITE_DATA, ...) and the driver draws into and reads only their targets.
enum OutputMask : unsigned {
  kOutColor = 1u << 0,   // R G B A
  kOutDepth = 1u << 1,   // Z, t_in, t_out, solid
  kOutNormal = 1u << 2,  // N.xyz, iterations
  kOutEntry = 1u << 3,   // uvw at entry, entry face
  kOutExit = 1u << 4,    // uvw at exit, exit face
  kOutIntervals = 1u << 5,  // intervals 2..4 and the interval count (two targets)
  kOutAll = 63u,           // the six float groups above
  kOutColor8 = 1u << 6,    // R G B A as 8-bit unsigned (PNG), rounded on the GPU exactly as encode_png rounds floats
  kOutColorHalf = 1u << 7, // R G B A as half floats (EXR)
  kOutZ = 1u << 8,         // Z alone, one float per pixel (EXR)
};

/// Whether a rasterized method (tessellate, raster-newton) draws its exit pass for these
/// outputs: only t_out, the exit's parameters and face and the first interval's end come from
/// it, and no image (PNG or EXR channel) holds them; traces (accuracy, peer, bench) read them.
inline bool draws_exit_pass(unsigned outputs) { return (outputs & (kOutDepth | kOutExit | kOutIntervals)) != 0; }

/// A draw, ready for a backend.
struct RenderPlan {
  std::string fragment_source;
  std::string vertex_source;
  std::uint64_t program_key = 0;  // source hash: equal sources share a compiled program
  int width = 0, height = 0;
  /// The program's coordinates: a world point x is (x − frame_origin) / frame_scale there
  /// (centred on the bounds, about one unit in size), which is where the GPU rounds to float.
  glm::dvec3 frame_origin{0.0};
  double frame_scale = 1.0;
  std::vector<UniformValue> uniforms;
  /// Intersect mode: segment P and Q per texel, RGBA float rows from the bottom (GL order).
  std::vector<float> segment_p, segment_q;
  bool flip_rows = true;  // images: row 0 at the top; intersect mode keeps GL order
  unsigned outputs = kOutAll;
  /// The render may stop between tiles (cancel, deadline); each tile also waits for the
  /// GPU, so cheap methods get larger tiles (plan_render picks by method).
  int tile_size = 256;
  Method method = Method::NewtonFd;
  /// Ray methods draw their footprint polygon (or one full-viewport triangle) per tile; a
  /// rasterized method (tessellate, raster-newton) draws each solid s as the vertex ranges
  /// `solid_draws[s]` (uniform u_solid = s; gl_VertexID counts from the range's first, so the
  /// vertex stage decodes face and quad from it), in a depth pass for the entry and, where
  /// `outputs` reads the exit, one for the exit (renderer/gl/driver_passes.cpp).
  bool rasterized = false;
  std::vector<std::vector<VertexRange>> solid_draws;
  /// Per solid: drawn in the entry pass only, its fragments writing the exit too
  /// (raster-newton's hull solids, clipped by planes).
  std::vector<bool> solid_entry_only;
  /// A rasterized scene whose solids run in more than one program (auto: the polished solids
  /// in this plan's program, the hulls in one of their own, so neither pays for the other:
  /// llvmpipe's cost per fragment grows with the program): the other programs' plans, and
  /// per solid of the scene which program draws it (0: this plan, g > 0: more_programs[g − 1])
  /// and its index there. Empty: this plan's program draws every solid.
  std::vector<RenderPlan> more_programs;
  std::vector<int> solid_program, solid_local;
  /// Camera images of ray methods with bounds (or planes): only pixels inside it can meet a
  /// solid; the rest is cleared to the miss values (what main.glsl writes there). Unset: the
  /// whole image (intersect mode, newton-fd, an eye at a solid's bounds).
  std::optional<ScreenFootprint> footprint;
  /// Solids apart on screen: each solid's own footprint, drawn one after the other (a pixel
  /// in two of them is shaded twice, to the same result), when together they cover clearly
  /// less than `footprint`, which still gives the tiled rectangle and what is cleared. Empty:
  /// draw `footprint`'s polygon.
  std::vector<ScreenFootprint> footprint_parts;
};

/// Plan for an image of a resolved scene (its facts, method and camera; nothing is sampled
/// again); `outputs` selects the channels to read back. Planning polls `stop` (code
/// generation) and throws gl::DrawCancelled when it says stop.
RenderPlan plan_render(const ResolvedScene& scene, unsigned outputs, const gl::StopToken& stop = {});

/// Plan that traces each segment of a resolved intersect request in its own fragment (the
/// same program as a render of that solid, in segment mode). Segment i sits at texel
/// (i % width, i / width).
RenderPlan plan_intersect(const ResolvedIntersect& request, const gl::StopToken& stop = {});

}  // namespace tpps
