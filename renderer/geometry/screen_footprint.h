#pragma once
// Screen footprint: the pixels of a camera image whose segments can reach what a solid's
// program can hit (its bounding box; for `planes`, its polytope). The fragment program runs
// only inside it and the rest of the image is cleared to the miss values, so a small solid
// in a large image costs little more than the clear and the read-back.
#include <optional>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "renderer/geometry/camera.h"

namespace tpps {

/// A rectangle of pixels in GL window coordinates (origin at the bottom left).
struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
  bool empty() const { return width <= 0 || height <= 0; }
};

/// The pixels to shade: a convex polygon (triangle fan, counter-clockwise, GL window
/// coordinates in pixels, at most kMaxFootprintCorners corners) and the pixel rectangle
/// around it (tiles and clears). Both empty when nothing can be hit on screen.
struct ScreenFootprint {
  static constexpr int kMaxFootprintCorners = 32;  // shaders/footprint.vert.glsl's array
  std::vector<glm::dvec2> polygon;
  PixelRect rect;
  /// The polygon's area in pixels (about how many pixels are shaded).
  double area() const;
};

/// The footprint of `shapes` (each the corner points of a convex set; together they hold
/// everything the program can hit): every pixel one of whose sub-pixel segments (any sample
/// position in the pixel) can meet a shape has its centre strictly inside the polygon, with
/// margins for float32 ray generation and rounding on the GPU. nullopt — shade the whole
/// image — when a shape reaches the plane of a perspective eye.
std::optional<ScreenFootprint> screen_footprint(const ResolvedCamera& camera,
                                                const std::vector<std::vector<glm::dvec3>>& shapes);

/// Whether an end of some pixel segment of `camera` (the eye or image-plane point P, or the
/// far end Q) can lie inside the box [lo, hi] (conservative: true when unsure). When false for
/// every solid, no segment starts or ends inside one and the programs skip their inside tests.
bool segment_ends_may_lie_in(const ResolvedCamera& camera, const glm::dvec3& lo, const glm::dvec3& hi);

}  // namespace tpps
