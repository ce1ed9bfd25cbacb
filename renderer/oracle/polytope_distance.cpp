// Distances to a Polytope's edges and surface, in double (for the accuracy harness's
// "ambiguous" test).
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "renderer/oracle/polytope.h"

namespace tpps {

namespace {
// Distance between segments a0→a1 and b0→b1 (closest points with clamping).
double segment_segment_distance(const glm::dvec3& a0, const glm::dvec3& a1, const glm::dvec3& b0, const glm::dvec3& b1) {
  const glm::dvec3 d1 = a1 - a0, d2 = b1 - b0, r = a0 - b0;
  const double a = glm::dot(d1, d1), e = glm::dot(d2, d2), f = glm::dot(d2, r);
  double s = 0.0, t = 0.0;
  if (a <= 0.0 && e <= 0.0) return glm::length(r);
  if (a <= 0.0) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = glm::dot(d1, r);
    if (e <= 0.0) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = glm::dot(d1, d2), denom = a * e - b * b;
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) t = 0.0, s = std::clamp(-c / a, 0.0, 1.0);
      else if (t > 1.0) t = 1.0, s = std::clamp((b - c) / a, 0.0, 1.0);
    }
  }
  return glm::length((a0 + s * d1) - (b0 + t * d2));
}

double point_segment_distance(const glm::dvec3& x, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 d = b - a;
  const double dd = glm::dot(d, d);
  const double s = dd > 0.0 ? std::clamp(glm::dot(x - a, d) / dd, 0.0, 1.0) : 0.0;
  return glm::length(x - (a + s * d));
}

// Is the projection of x onto the facet's plane inside its polygon?
bool projects_inside(const Polytope& poly, const PolytopeFacet& f, const glm::dvec3& x) {
  const std::size_t n = f.vertices.size();
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3& a = poly.vertices[f.vertices[i]];
    const glm::dvec3& b = poly.vertices[f.vertices[(i + 1) % n]];
    if (glm::dot(glm::cross(b - a, x - a), f.normal) < 0.0) return false;
  }
  return true;
}
}  // namespace

double distance_to_edges(const Polytope& poly, const Segment& s) {
  double best = INFINITY;
  for (const auto& [i, j] : poly.edges)
    best = std::min(best, segment_segment_distance(s.p, s.q, poly.vertices[i], poly.vertices[j]));
  return best;
}

double distance_to_surface(const Polytope& poly, const glm::dvec3& x) {
  double best = INFINITY;
  for (const PolytopeFacet& f : poly.facets)
    if (projects_inside(poly, f, x)) best = std::min(best, std::abs(glm::dot(f.normal, x) + f.offset));
  for (const auto& [i, j] : poly.edges)
    best = std::min(best, point_segment_distance(x, poly.vertices[i], poly.vertices[j]));
  return best;
}

}  // namespace tpps
