#pragma once
// The camera: request -> resolved basis (defaults from the paper), and the segment P→Q of a
// pixel. shaders/ray.glsl computes the same segment on the GPU; the CPU version exists for
// the oracle and for documentation (api.md) and the two are tested against each other.
#include <vector>

#include <glm/vec3.hpp>

#include "renderer/geometry/solid_checks.h"
#include "renderer/scene/scene.h"

namespace tpps {

/// Everything the ray generator needs; see api.md "Pixel rays".
struct ResolvedCamera {
  glm::dvec3 eye{0.0}, target{0.0};
  glm::dvec3 forward{0.0, 0.0, -1.0}, right{1.0, 0.0, 0.0}, up{0.0, 1.0, 0.0};
  double far = 100.0;
  Projection projection = Projection::Perspective;
  double extent_x = 0.5, extent_y = 0.5;  // half size of the image plane (at distance 1, or ortho)
  int width = 1, height = 1;
};

/// Fills in the paper's defaults: target = centroid of all points, orbit radius
/// 2·max|coordinate|, far = enough to reach past the farthest point of every solid's bounds
/// (`solid_bounds`, one per solid: the resolved scene's facts; resolve_scene calls this).
ResolvedCamera resolve_camera(const Scene& scene, const std::vector<Bounds>& solid_bounds);

/// The segment for pixel (x, y), row 0 at the top; x, y are pixel indices, the ray goes
/// through the pixel centre (x + 0.5, y + 0.5) unless sub-pixel offsets are given.
Segment pixel_segment(const ResolvedCamera& camera, int x, int y, double dx = 0.5,
                      double dy = 0.5);

}  // namespace tpps
