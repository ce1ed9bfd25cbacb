#include "renderer/geometry/screen_footprint.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace tpps {

namespace {

double cross(const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Convex hull, counter-clockwise, collinear points dropped (Andrew's monotone chain).
std::vector<glm::dvec2> convex_hull(std::vector<glm::dvec2> points) {
  std::sort(points.begin(), points.end(),
            [](const glm::dvec2& a, const glm::dvec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  std::vector<glm::dvec2> hull(2 * points.size());
  std::size_t k = 0;
  for (const glm::dvec2& p : points) {  // lower chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

// The part of a convex polygon with coordinate `axis` on the `keep_low` side of `limit`
// (one step of Sutherland–Hodgman clipping).
std::vector<glm::dvec2> clip(const std::vector<glm::dvec2>& poly, int axis, double limit, bool keep_low) {
  std::vector<glm::dvec2> out;
  auto inside = [&](const glm::dvec2& p) { return keep_low ? p[axis] <= limit : p[axis] >= limit; };
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const glm::dvec2& a = poly[i];
    const glm::dvec2& b = poly[(i + 1) % poly.size()];
    if (inside(a)) out.push_back(a);
    if (inside(a) != inside(b)) {
      const double t = (limit - a[axis]) / (b[axis] - a[axis]);
      glm::dvec2 p = a + t * (b - a);
      p[axis] = limit;
      out.push_back(p);
    }
  }
  return out;
}

}  // namespace

double ScreenFootprint::area() const {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const glm::dvec2& a = polygon[i];
    const glm::dvec2& b = polygon[(i + 1) % polygon.size()];
    twice += a.x * b.y - a.y * b.x;
  }
  return 0.5 * std::abs(twice);
}

std::optional<ScreenFootprint> screen_footprint(const ResolvedCamera& cam,
                                                const std::vector<std::vector<glm::dvec3>>& shapes) {
  const bool perspective = cam.projection == Projection::Perspective;
  std::vector<glm::dvec2> projected;
  double s_max = 0.0;  // largest |image-plane coordinate| reached, for the ray rounding margin
  for (const std::vector<glm::dvec3>& shape : shapes) {
    if (shape.empty()) continue;
    // The GPU sees the shape and the eye rounded to float (relative 6e-8 of their distance
    // from the plan's origin); growing by 1e-5 of the scene's size covers that with room to
    // spare. A cube around each corner: the grown set's corners.
    glm::dvec3 lo = shape[0], hi = shape[0];
    for (const glm::dvec3& p : shape) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    const double grow = 1e-5 * (glm::length(hi - lo) + glm::length(0.5 * (lo + hi) - cam.eye));
    for (const glm::dvec3& p : shape)
      for (int c = 0; c < 8; ++c) {
        const glm::dvec3 corner = p + grow * glm::dvec3(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
        const glm::dvec3 d = corner - cam.eye;
        double sx = glm::dot(d, cam.right), sy = glm::dot(d, cam.up);
        if (perspective) {
          const double depth = glm::dot(d, cam.forward);
          if (!(depth > 1e-6 * glm::length(d))) return std::nullopt;  // at or behind the eye plane
          sx /= depth;
          sy /= depth;
        }
        if (!std::isfinite(sx) || !std::isfinite(sy)) return std::nullopt;
        s_max = std::max({s_max, std::abs(sx), std::abs(sy)});
        // Inverse of camera.cpp's pixel_segment, in GL window coordinates (y up from the
        // bottom): image x = window x, image y = height - window y.
        projected.push_back({(sx / cam.extent_x + 1.0) * 0.5 * cam.width, (sy / cam.extent_y + 1.0) * 0.5 * cam.height});
      }
  }
  ScreenFootprint fp;
  std::vector<glm::dvec2> hull = convex_hull(std::move(projected));
  if (hull.empty()) return fp;
  // Float ray generation: the direction is off by a few ulps of (1 + |s|), which is this many
  // pixels. A pixel's samples lie in its unit square, so a pixel meets the hull when its
  // centre is within 0.5 (per axis) of it; one pixel of margin more makes that strict.
  const double ulps = 16.0 * std::ldexp(1.0, -23) * (1.0 + s_max);
  const double mx = 1.0 + ulps * cam.width / (2.0 * cam.extent_x);
  const double my = 1.0 + ulps * cam.height / (2.0 * cam.extent_y);
  std::vector<glm::dvec2> grown;  // the hull ⊕ a square of half-size (mx, my)
  for (const glm::dvec2& p : hull)
    for (int c = 0; c < 4; ++c) grown.push_back(p + glm::dvec2(c & 1 ? mx : -mx, c & 2 ? my : -my));
  std::vector<glm::dvec2> poly = convex_hull(std::move(grown));
  // Off-screen parts clipped away (a pixel outside the window is never shaded anyway).
  poly = clip(poly, 0, -1.0, false);
  poly = clip(poly, 0, cam.width + 1.0, true);
  poly = clip(poly, 1, -1.0, false);
  poly = clip(poly, 1, cam.height + 1.0, true);
  if (poly.size() < 3) return fp;
  glm::dvec2 lo = poly[0], hi = poly[0];
  for (const glm::dvec2& p : poly) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(lo.x))), x1 = std::min(cam.width - 1, static_cast<int>(std::floor(hi.x)));
  const int y0 = std::max(0, static_cast<int>(std::floor(lo.y))), y1 = std::min(cam.height - 1, static_cast<int>(std::floor(hi.y)));
  if (x0 > x1 || y0 > y1) return fp;
  fp.rect = {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
  if (poly.size() > static_cast<std::size_t>(ScreenFootprint::kMaxFootprintCorners))
    poly = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};  // too many corners for the shader: its box
  fp.polygon = std::move(poly);
  return fp;
}

namespace {
// Nearest and farthest distance from `x` to the box [lo, hi].
double box_distance_min(const glm::dvec3& x, const glm::dvec3& lo, const glm::dvec3& hi) {
  return glm::length(glm::max(glm::max(lo - x, x - hi), glm::dvec3(0.0)));
}
double box_distance_max(const glm::dvec3& x, const glm::dvec3& lo, const glm::dvec3& hi) {
  return glm::length(glm::max(glm::abs(x - lo), glm::abs(x - hi)));
}
bool boxes_overlap(const glm::dvec3& alo, const glm::dvec3& ahi, const glm::dvec3& blo, const glm::dvec3& bhi) {
  return glm::all(glm::lessThanEqual(alo, bhi)) && glm::all(glm::lessThanEqual(blo, ahi));
}
}  // namespace

bool segment_ends_may_lie_in(const ResolvedCamera& camera, const glm::dvec3& lo, const glm::dvec3& hi) {
  // A margin for float32 ray generation on the GPU (relative to the sizes in play).
  const double scale = std::max({glm::length(camera.eye), glm::length(hi - lo), glm::length(lo), camera.far});
  const glm::dvec3 margin(1e-5 * scale);
  const glm::dvec3 blo = lo - margin, bhi = hi + margin;
  if (camera.projection == Projection::Perspective) {
    // P is the eye; Q lies at distance `far` from it.
    if (boxes_overlap(camera.eye, camera.eye, blo, bhi)) return true;
    const double slack = 1e-5 * scale;
    return box_distance_min(camera.eye, blo, bhi) <= camera.far + slack &&
           camera.far - slack <= box_distance_max(camera.eye, blo, bhi);
  }
  // Orthographic: P on the image-plane rectangle, Q = P + far · forward.
  glm::dvec3 plo(INFINITY), phi(-INFINITY);
  for (int i = 0; i < 4; ++i) {
    const glm::dvec3 p = camera.eye + (i & 1 ? 1.0 : -1.0) * camera.extent_x * camera.right +
                         (i & 2 ? 1.0 : -1.0) * camera.extent_y * camera.up;
    plo = glm::min(plo, p);
    phi = glm::max(phi, p);
  }
  const glm::dvec3 shift = camera.far * camera.forward;
  return boxes_overlap(plo, phi, blo, bhi) || boxes_overlap(plo + shift, phi + shift, blo, bhi);
}

}  // namespace tpps

