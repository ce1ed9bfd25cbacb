#pragma once
// Generated GLSL: exactly the solids and the method a scene uses, nothing numeric baked in
// (points and colours are uniforms), so moving the camera or a point never recompiles.
#include <cstdint>
#include <string>
#include <vector>

#include "renderer/scene/scene.h"
#include "renderer/core/stop_token.h"

namespace tpps {

/// What a method needs generated beyond M itself: nothing more than the scene and the
/// method use ("model no more than a scene needs").
struct ShaderFeatures {
  // Program variant: constants, so the compiler drops what a draw does not use (llvmpipe
  // pays for every instruction of a program, taken or not).
  bool segment_mode = false;  // segments from textures (intersect) instead of camera rays
  bool orthographic = false;
  // An end of some segment (the eye, a far end, an intersect segment) may lie inside a
  // solid's bounds: the methods then run their inside tests at segment ends (ENDS_MAY_BE_INSIDE).
  bool ends_may_be_inside = true;
  int samples_per_axis = 1;   // n for n x n samples per pixel
  bool want_normal = true;    // shade with the method's normal
  bool want_params = true;    // (u, v, w) at entry/exit
  bool write_data = true;     // depth, normal, entry, exit targets
  bool write_intervals = true;
  /// A rasterized method draws its exit (farthest-root) pass (draws_exit_pass): raster-newton's
  /// exit-only searches and solve_inside.glsl are in its program (RASTER_EXIT_PASS) only then,
  /// so an image's program holds none of their text.
  bool exit_pass = true;
  bool color_unorm8 = false;  // out_color goes to an 8-bit target: round as encode_png does
  bool color_half = false;    // out_color goes to a half-float target: round to nearest half
  bool derivatives = false;   // solid_eval(): M and dM/du, dM/dv, dM/dw
  bool bounds = false;        // per-solid bounding boxes (solid_span)
  bool face_bounds = false;   // per-face bounding boxes (face_may_hit)
  bool planes = false;        // face-plane arrays with per-solid ranges
  bool fp64 = false;          // planes: clip in double (real = double)
  std::vector<std::size_t> plane_counts;  // planes per solid
  bool curved_flags = false;  // SOLID_CURVED[] and SOLID_SEEDS[] constants
  std::vector<bool> curved;
  /// Per solid: a face collapses to an edge or a point (a pole, an axis), where Newton's
  /// basins are small: newton and march seed each face at 7 points there, 5 elsewhere.
  std::vector<bool> collapsed;
  /// Per solid, the method tracing it, when one program runs several (auto's per-solid
  /// choice): each method file is included with its entry points renamed, trace() loops over
  /// each method's solids (SOLID_GROUPS) and method_normal dispatches on SOLID_METHOD[s].
  /// Empty: one method.
  std::vector<Method> solid_methods;
  /// raster-newton only: per solid, whether it is drawn as its hull and traced by the closed
  /// form (auto's choice for a certified convex faceted solid beside a curved one; plan_groups
  /// puts them in a program of their own, so all are or none is): RASTER_HULLS in both stages,
  /// and method_planes.glsl as planes_intersect. Empty: none.
  std::vector<bool> hull_solids;
};

/// The generated part of a program: one function per solid, dispatch, counts.
/// Only structure (weight expressions, point and plane counts) enters the text. Subexpressions
/// the weights (or their derivatives) share become locals (expr::to_glsl_group). Polls `stop`
/// between solids and derivatives (throws gl::DrawCancelled).
std::string generate_solids_glsl(const std::vector<Solid>& solids, const ShaderFeatures& features,
                                 const gl::StopToken& stop = {});

/// The complete fragment program: prelude + solids + method + main, from shaders/*.glsl.
std::string assemble_fragment_program(const std::vector<Solid>& solids, Method method,
                                      const ShaderFeatures& features, const gl::StopToken& stop = {});

/// The vertex program: the screen footprint's triangle fan or a full-viewport triangle for
/// the ray methods (footprint.vert.glsl); for a rasterized
/// method (tessellate, raster-newton) the generated solids and its vertex stage (MethodInfo::vertex_file).
std::string vertex_program(const std::vector<Solid>& solids, Method method, const ShaderFeatures& features,
                           const gl::StopToken& stop = {});

/// 64-bit FNV-1a of a program's source: the program-cache key.
std::uint64_t source_hash(const std::string& source);

}  // namespace tpps
