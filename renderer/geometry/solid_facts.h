#pragma once
// What planning, the footprint, `auto`, the camera and the CPU reference need to know about
// one solid, derived from its weights once: the sampled bounds, the face analysis (planar,
// collapsed, convex faceted planes) and, for the methods that skip face systems by box, the
// per-face bounds. resolve_scene (renderer/resolve) computes them once per request; nothing
// downstream samples the solid again.
#include <array>
#include <atomic>
#include <cstdint>
#include <optional>
#include <vector>

#include "renderer/core/stop_token.h"
#include "renderer/geometry/face_planes.h"
#include "renderer/geometry/solid_checks.h"
#include "renderer/scene/scene.h"

namespace tpps {

/// The derived facts of one solid.
struct SolidFacts {
  Bounds bounds;        // sampled_bounds, grown until it provably holds the solid (certified_bounds)
  FaceAnalysis faces;   // analyze_faces (reads `bounds`)
  /// all_face_bounds made certain (certified_face_bounds), when asked for (newton and march
  /// read them; planes does not).
  std::optional<std::vector<Bounds>> face_bounds;
  /// face_curvature_bounds (face_curvature.h), for raster-newton's growth; resolve_scene
  /// adds it when that method runs.
  std::optional<std::array<double, 6>> face_curvature;
};

/// The facts of `solid`; `with_face_bounds` adds the per-face boxes. Results are kept by the
/// solid's content (the last 128 solids), so a re-render of the same solid with another
/// camera or method samples nothing. Polls `stop` (gl::DrawCancelled). Throws UserError with
/// an empty path (the caller names the solid) for a solid that no finite box holds.
SolidFacts solid_facts(const Solid& solid, bool with_face_bounds, const gl::StopToken& stop = {});

/// How often each sampling analysis has run in this process (misses of solid_facts' memo):
/// the unit tests check that a render or an intersect samples every solid once.
struct SamplingCounts {
  std::uint64_t bounds = 0, faces = 0, face_bounds = 0;
};
SamplingCounts sampling_counts();

}  // namespace tpps
