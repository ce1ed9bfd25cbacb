#include "renderer/plan/raster_growth.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "renderer/core/error.h"
#include "renderer/geometry/face_curvature.h"
#include "renderer/scene/methods.h"
#include "renderer/scene/scene_json.h"

namespace tpps {

std::vector<float> raster_growth_ndc(const ResolvedScene& resolved, int n) {
  const ResolvedCamera& cam = resolved.camera;
  const bool ortho = cam.projection == Projection::Orthographic;
  const double margin_x = 2.0 * kGrowMarginPixels / cam.width, margin_y = 2.0 * kGrowMarginPixels / cam.height;
  std::vector<float> out;
  for (std::size_t s = 0; s < resolved.facts.size(); ++s) {
    const SolidFacts& f = resolved.facts[s];
    if (resolved.solid_methods[s] == Method::Planes) {  // drawn as its exact outline: the margin only
      for (int face = 0; face < 6; ++face) out.insert(out.end(), {float(margin_x), float(margin_y)});
      continue;
    }
    if (!f.face_curvature) throw InternalError("resolve_scene bounded no face curvature for raster-newton");
    // Per unit of world length: how far NDC x and y may move at most inside the bounds.
    double per_x = 1.0 / cam.extent_x, per_y = 1.0 / cam.extent_y;
    if (!ortho) {
      double w_min = INFINITY, sx = 0.0, sy = 0.0;
      for (const glm::dvec3& c : f.bounds.corners()) {
        const glm::dvec3 r = c - cam.eye;
        const double w = glm::dot(r, cam.forward);
        w_min = std::min(w_min, w);
        sx = std::max(sx, std::abs(glm::dot(r, cam.right) / w));
        sy = std::max(sy, std::abs(glm::dot(r, cam.up) / w));
      }
      if (!(w_min > 0.0))
        throw UserError("camera",
                        "raster-newton needs every solid in front of the eye (solids[" + std::to_string(s) +
                            "] reaches the eye's plane); use newton",
                        "not_renderable");
      per_x = std::sqrt(1.0 + sx * sx) / (w_min * cam.extent_x);
      per_y = std::sqrt(1.0 + sy * sy) / (w_min * cam.extent_y);
    }
    for (int face = 0; face < 6; ++face) {
      const double e = chord_error((*f.face_curvature)[face], n);
      out.push_back(static_cast<float>(std::min(kGrowCapNdc, e * per_x + margin_x)));
      out.push_back(static_cast<float>(std::min(kGrowCapNdc, e * per_y + margin_y)));
    }
  }
  return out;
}

double raster_band_pixels(const ResolvedScene& resolved, int n) {
  const std::vector<float> grow = raster_growth_ndc(resolved, n);
  const ResolvedCamera& cam = resolved.camera;
  const double margin_x = 2.0 * kGrowMarginPixels / cam.width, margin_y = 2.0 * kGrowMarginPixels / cam.height;
  double widest = 0.0;
  for (std::size_t s = 0; s < resolved.solid_methods.size(); ++s) {
    if (resolved.solid_methods[s] != Method::RasterNewton) continue;
    for (int face = 0; face < 6; ++face) {
      if (resolved.facts[s].faces.face_degenerate[face]) continue;  // not drawn
      const std::size_t k = 12 * s + 2 * static_cast<std::size_t>(face);
      // A growth at the cap (an unbounded bend, or one beyond the screen): no grid narrows it.
      if (!(grow[k] < kGrowCapNdc) || !(grow[k + 1] < kGrowCapNdc)) return INFINITY;
      widest = std::max(widest, (grow[k] - margin_x) * 0.5 * cam.width);
      widest = std::max(widest, (grow[k + 1] - margin_y) * 0.5 * cam.height);
    }
  }
  return widest;
}

int raster_newton_grid(const ResolvedScene& resolved, int asked) {
  if (asked > 0) return asked;
  int grid = kRasterGrids[0];
  for (int n : kRasterGrids) {
    MethodOptions options;
    options.tessellation = n;
    if (rasterized_triangles(Method::RasterNewton, options, resolved.scene.solids.size()) > kMaxTessellationTriangles)
      break;  // (not at 64 solids of N = 16: 1.4 M triangles)
    const double band = raster_band_pixels(resolved, n);
    if (!std::isfinite(band)) break;  // capped (then at the coarsest grid too): a finer one is only dearer
    grid = n;
    if (band <= kRasterBandPixels) break;
  }
  return grid;
}

}  // namespace tpps
