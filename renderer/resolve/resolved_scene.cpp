#include "renderer/resolve/resolved_scene.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

#include "renderer/core/error.h"
#include "renderer/scene/scene_json.h"
#include "renderer/geometry/face_curvature.h"

namespace tpps {

namespace {
// solid_facts, its errors named after the solid (`path`).
SolidFacts facts_at(const std::string& path, const Solid& solid, bool with_face_bounds, const gl::StopToken& stop) {
  try {
    return solid_facts(solid, with_face_bounds, stop);
  } catch (const UserError& e) {
    if (!e.path().empty()) throw;
    throw UserError(path + ".weights", e.message(), e.kind());
  }
}
}  // namespace

bool method_reads_face_bounds(Method method) { return method == Method::Newton || method == Method::March; }

bool raster_newton_fits(const Scene& scene, const std::vector<SolidFacts>& facts, const ResolvedCamera& cam) {
  if (scene.image.samples != 1) return false;
  // Its triangles within the limit (method_options.tessellation is checked against the method
  // asked for, which is auto), and a curvature bound that holds everywhere: weights with kinks
  // (abs, min, max, sign) bend where their second derivatives do not say (face_curvature.h).
  // The certified convex faceted solids are drawn as their hulls and clipped by planes.
  std::size_t curved = 0;
  for (std::size_t i = 0; i < scene.solids.size(); ++i) {
    if (facts[i].faces.convex_faceted) continue;
    ++curved;
    for (const expr::NodePtr& weight : scene.solids[i].weights)
      if (expr::has_kinks(*weight)) return false;
  }
  if (rasterized_triangles(Method::RasterNewton, scene.method_options, curved) > kMaxTessellationTriangles) return false;
  for (const SolidFacts& f : facts) {
    const RayEndsOutside ends = pixel_ray_ends_outside(f.bounds, cam);
    if (!ends.start || !ends.end) return false;
  }
  return true;
}

RayEndsOutside pixel_ray_ends_outside(const Bounds& b, const ResolvedCamera& camera) {
  constexpr double kMargin = 1e-3;  // of the far distance: the bounds clear both ends of every pixel ray
  const bool ortho = camera.projection == Projection::Orthographic;
  RayEndsOutside out;
  for (const glm::dvec3& c : b.corners()) {
    const double w = glm::dot(c - camera.eye, camera.forward);
    // Pixel rays end on the far sphere around the eye (perspective) or the far plane (orthographic).
    const double reach = ortho ? w : glm::length(c - camera.eye);
    out.start = out.start && w > kMargin * camera.far;
    out.end = out.end && reach < (1.0 - kMargin) * camera.far;
  }
  return out;
}

ResolvedScene resolve_scene(Scene scene, const gl::StopToken& stop) {
  gl::throw_if_stopped(stop);
  ResolvedScene r;
  const Method asked = scene.method;
  // Face boxes are read by newton and march only: sampled when the request may run them.
  const bool may_need_face_bounds = asked == Method::Auto || method_reads_face_bounds(asked);
  bool all_convex_faceted = true;
  std::vector<Bounds> bounds;
  for (const Solid& s : scene.solids) {
    r.facts.push_back(facts_at("solids[" + std::to_string(r.facts.size()) + "]", s, false, stop));
    all_convex_faceted = all_convex_faceted && r.facts.back().faces.convex_faceted;
    bounds.push_back(r.facts.back().bounds);
  }
  r.camera = resolve_camera(scene, bounds);
  // auto: planes when every solid is certified convex faceted; raster-newton when the solids
  // lie wholly between the eye and the far plane (raster_newton_fits) and the face curvature of
  // each curved one is bounded (the certified convex faceted ones are then drawn as their hulls
  // and clipped by planes, in the same program); else per solid, the closed form for what is
  // certified convex faceted and newton for the rest, in one program (the scene's method is
  // then newton: tiles, ENDS_MAY_BE_INSIDE).
  if (asked == Method::Auto && !all_convex_faceted && raster_newton_fits(scene, r.facts, r.camera)) {
    std::vector<std::array<double, 6>> curvature;
    bool bounded = true;
    for (std::size_t i = 0; i < scene.solids.size() && bounded; ++i) {
      curvature.push_back(r.facts[i].faces.convex_faceted ? std::array<double, 6>{}
                                                          : face_curvature_bounds(scene.solids[i], stop));
      bounded = std::all_of(curvature.back().begin(), curvature.back().end(), [](double x) { return std::isfinite(x); });
    }
    if (bounded) {
      r.method = Method::RasterNewton;
      for (std::size_t i = 0; i < scene.solids.size(); ++i) {
        const bool hull = r.facts[i].faces.convex_faceted;
        r.solid_methods.push_back(hull ? Method::Planes : Method::RasterNewton);
        if (!hull) r.facts[i].face_curvature = curvature[i];
      }
    }
  }
  if (r.solid_methods.empty()) {
    r.method = asked != Method::Auto ? asked : all_convex_faceted ? Method::Planes : Method::Newton;
    for (const SolidFacts& f : r.facts)
      r.solid_methods.push_back(asked != Method::Auto ? asked
                                : f.faces.convex_faceted ? Method::Planes
                                                         : Method::Newton);
  }
  if (may_need_face_bounds)
    for (std::size_t i = 0; i < scene.solids.size(); ++i)
      if (method_reads_face_bounds(r.solid_methods[i]))
        r.facts[i] = facts_at("solids[" + std::to_string(i) + "]", scene.solids[i], true, stop);
  if (r.method == Method::RasterNewton)  // how far its coarse tessellation must grow
    for (std::size_t i = 0; i < scene.solids.size(); ++i)
      if (!r.facts[i].face_curvature && r.solid_methods[i] == Method::RasterNewton)
        r.facts[i].face_curvature = face_curvature_bounds(scene.solids[i], stop);
  r.scene = std::move(scene);
  return r;
}

ResolvedIntersect resolve_intersect(IntersectRequest request, const gl::StopToken& stop) {
  gl::throw_if_stopped(stop);
  ResolvedIntersect r;
  r.facts = facts_at("solid", request.solid, false, stop);
  r.method = request.method != Method::Auto ? request.method
             : r.facts.faces.convex_faceted   ? Method::Planes
                                              : Method::March;
  if (method_reads_face_bounds(r.method)) r.facts = facts_at("solid", request.solid, true, stop);
  r.request = std::move(request);
  return r;
}

}  // namespace tpps
