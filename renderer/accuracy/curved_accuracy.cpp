#include "renderer/accuracy/curved_accuracy.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "renderer/accuracy/trace.h"
#include "renderer/geometry/camera.h"
#include "renderer/reference/curved_reference.h"
#include "renderer/resolve/resolved_scene.h"

namespace tpps {

CurvedAccuracy run_curved_accuracy(RenderDevice& device, const Scene& scene, Method method, double depth_relative) {
  CurvedAccuracy r;
  Scene with_method = scene;
  with_method.method = method;
  const ResolvedScene resolved = resolve_scene(std::move(with_method));
  r.method = resolved.method;
  r.width = scene.image.width;
  r.height = scene.image.height;
  const PixelTrace traced = trace_pixels(device, scene, method);  // auto resolves per solid there
  const std::vector<Segment>& segments = traced.segments;
  const auto& mine = traced.hits;
  const auto ref = reference_intersect_scene(scene.solids, segments);
  double size = 0.0;
  for (const SolidFacts& f : resolved.facts) size = std::max(size, glm::length(f.bounds.hi - f.bounds.lo));
  for (std::size_t i = 0; i < segments.size(); ++i) {
    ++r.pixels;
    r.hits_method += mine[i].hit;
    r.hits_reference += ref[i].hit;
    if (mine[i].hit != ref[i].hit) {
      (ref[i].hit ? r.holes : r.spurious) += 1;
      continue;
    }
    if (!mine[i].hit) continue;
    const double e = std::max(std::abs(mine[i].t_in - ref[i].t_in), std::abs(mine[i].t_out - ref[i].t_out));
    r.t_error.add(e);
    if (e * glm::length(segments[i].q - segments[i].p) > depth_relative * size) ++r.depth_off;
  }
  return r;
}

nlohmann::json curved_accuracy_json(const CurvedAccuracy& r) {
  return {{"method", to_string(r.method)},
          {"against", "reference"},
          {"image", {{"width", r.width}, {"height", r.height}}},
          {"coverage",
           {{"pixels", r.pixels},
            {"hits_method", r.hits_method},
            {"hits_reference", r.hits_reference},
            {"mismatches", r.holes + r.spurious + r.depth_off},
            {"wrong", r.holes + r.spurious + r.depth_off},
            {"wrong_holes", r.holes},
            {"wrong_spurious", r.spurious},
            {"wrong_depth", r.depth_off}}},
          {"depth", {{"pixels_both_hit", r.t_error.count}, {"t", r.t_error.to_json()}}}};
}

}  // namespace tpps
