#pragma once
// The resolve stage: after parsing, a request is turned once into what every later stage
// reads — per solid its facts (bounds, face analysis; solid_facts.h) and the method that
// runs for it, and the camera with its defaults filled in. Planning, the CPU methods, the
// footprint and `auto` read these; none of them samples a solid or chooses a method again.
#include <vector>

#include "renderer/core/stop_token.h"
#include "renderer/geometry/camera.h"
#include "renderer/geometry/solid_facts.h"
#include "renderer/scene/scene.h"

namespace tpps {

/// A render request, resolved.
struct ResolvedScene {
  Scene scene;                     // as parsed (scene.method is what was asked for)
  std::vector<SolidFacts> facts;   // per solid, in scene.solids order
  /// What runs: the request's method, or what auto chose — planes when every solid is
  /// certified convex faceted; raster-newton when the solids lie in front of the eye and before
  /// the far plane (raster_newton_fits), with the certified convex faceted ones drawn as their
  /// hulls and clipped by planes (solid_methods says Planes for them); else newton (and then
  /// planes for the solids that are certified convex faceted).
  Method method = Method::Auto;
  std::vector<Method> solid_methods;  // per solid: what traces it (answers list it)
  ResolvedCamera camera;
};

/// Whether every pixel ray of `camera` starts outside the box `b` (its corners lie beyond the
/// eye's plane, where perspective rays start at the eye and orthographic ones in its plane) and
/// ends outside it (nearer than the far sphere, or the far plane when orthographic), each by
/// 1e-3 of the far distance. raster_newton_fits asks both; raster-newton's culling
/// (renderer/plan/raster_cull.h) each for its pass.
struct RayEndsOutside {
  bool start = true, end = true;
};
RayEndsOutside pixel_ray_ends_outside(const Bounds& b, const ResolvedCamera& camera);

/// Whether auto may render `scene` (its solids' `facts`) with raster-newton: one sample per
/// pixel; the solids that are not certified convex faceted (those raster-newton polishes)
/// without kinks in their weights (abs, min, max, sign: its growth bound holds only between
/// them) and their triangles within kMaxTessellationTriangles; and every corner of every
/// solid's bounds strictly in front of the eye's plane and nearer than the far end of the pixel
/// rays (the far sphere, or plane when orthographic; so no pixel ray starts or ends inside a
/// solid: raster-newton finds surfaces, not segment ends).
bool raster_newton_fits(const Scene& scene, const std::vector<SolidFacts>& facts, const ResolvedCamera& camera);

/// An intersect request, resolved.
struct ResolvedIntersect {
  IntersectRequest request;
  SolidFacts facts;
  Method method = Method::Auto;
};

/// Resolves `scene`: samples each solid once (memoized by content), chooses the method per
/// solid (auto: `planes` for a certified convex faceted solid, raster-newton for the curved
/// ones when the scene fits, else `newton` for them, one program for all) and the camera. Polls `stop` (gl::DrawCancelled).
ResolvedScene resolve_scene(Scene scene, const gl::StopToken& stop = {});

/// The same for `tpps intersect` / POST /v1/intersect, where every interval counts: auto picks
/// `planes` for a certified convex faceted solid and `march` (all intervals) otherwise —
/// `newton`'s convex semantics would join the two chords of a non-convex solid into one.
ResolvedIntersect resolve_intersect(IntersectRequest request, const gl::StopToken& stop = {});

/// Whether `method`'s program reads per-face bounds (face systems skipped by box).
bool method_reads_face_bounds(Method method);

}  // namespace tpps
