// Plan-time decision whether `exact` applies: every parameter face planar (or degenerate),
// every planar face on a facet of the hull of the corner images, every sampled boundary
// point inside that hull, every facet covered by a face. All sampling in double.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "renderer/oracle/exact.h"
#include "renderer/core/error.h"
#include "renderer/oracle/exact_polytope.h"
#include "renderer/api/render_api.h"
#include "renderer/geometry/solid_checks.h"

namespace tpps {

namespace oracle {

namespace {
constexpr int kFaceGrid = 8;               // (kFaceGrid+1)² samples per parameter face
constexpr double kRelativeTolerance = 1e-9;  // of max(|coordinate|, diameter)

[[noreturn]] void not_convex(const std::string& path, const std::string& why) {
  throw UserError(path, "exact needs a convex faceted solid: " + why, "not_renderable");
}

std::vector<glm::dvec3> sample_face(const Solid& solid, int face) {
  std::vector<glm::dvec3> out;
  const int fixed = face / 2;
  const double value = face & 1;
  for (int i = 0; i <= kFaceGrid; ++i)
    for (int j = 0; j <= kFaceGrid; ++j) {
      const double x = double(i) / kFaceGrid, y = double(j) / kFaceGrid;
      glm::dvec3 uvw = fixed == 0 ? glm::dvec3(value, x, y) : fixed == 1 ? glm::dvec3(x, value, y) : glm::dvec3(x, y, value);
      out.push_back(evaluate_point(solid, uvw.x, uvw.y, uvw.z));
    }
  return out;
}

// The plane of a sampled face (unit normal, point on it); false when the face collapses to
// a point or a segment (no facet).
bool face_plane(const std::vector<glm::dvec3>& s, double tol, glm::dvec3& normal, glm::dvec3& origin) {
  std::size_t i0 = 0, i1 = 0, i2 = 0;
  double best = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j)
      if (double d = glm::length(s[j] - s[i]); d > best) best = d, i0 = i, i1 = j;
  if (best <= tol) return false;
  const glm::dvec3 axis = (s[i1] - s[i0]) / best;
  best = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (double d = glm::length(glm::cross(axis, s[i] - s[i0])); d > best) best = d, i2 = i;
  if (best <= tol) return false;
  normal = glm::normalize(glm::cross(axis, s[i2] - s[i0]));
  origin = s[i0];
  return true;
}

double plane_distance(const PolytopeFacet& f, const glm::dvec3& x) { return glm::dot(f.normal, x) + f.offset; }
}  // namespace

std::vector<ExactPoint> exact_corners(const Solid& solid) {
  std::vector<ExactPoint> out;
  for (int k = 0; k < 8; ++k) {
    const double u = k & 1, v = (k >> 1) & 1, w = (k >> 2) & 1;
    ExactPoint p{0, 0, 0};
    for (std::size_t i = 0; i < solid.points.size(); ++i) {
      const mpq_class f(expr::eval(*solid.weights[i], u, v, w));
      p.x += mpq_class(solid.points[i].x) * f;
      p.y += mpq_class(solid.points[i].y) * f;
      p.z += mpq_class(solid.points[i].z) * f;
    }
    out.push_back(std::move(p));
  }
  return out;
}

ExactPolytope build_exact_polytope(const Solid& solid, const std::string& path) {
  const std::vector<ExactPoint> corners = exact_corners(solid);
  double scale = 0.0, diameter = 0.0;
  std::vector<glm::dvec3> approx;
  for (const ExactPoint& c : corners) {
    approx.emplace_back(c.x.get_d(), c.y.get_d(), c.z.get_d());
    scale = std::max({scale, std::abs(approx.back().x), std::abs(approx.back().y), std::abs(approx.back().z)});
  }
  for (const glm::dvec3& a : approx)
    for (const glm::dvec3& b : approx) diameter = std::max(diameter, glm::length(a - b));
  std::vector<std::vector<glm::dvec3>> samples(6);
  for (int f = 0; f < 6; ++f) samples[f] = sample_face(solid, f);
  const double tol = kRelativeTolerance * std::max(scale, diameter);

  std::vector<bool> has_facet(6, false);
  for (int f = 0; f < 6; ++f) {
    glm::dvec3 n, o;
    if (!face_plane(samples[f], tol, n, o)) continue;  // degenerate: an edge or a point
    for (const glm::dvec3& x : samples[f])
      if (std::abs(glm::dot(n, x - o)) > tol) not_convex(path, "face " + face_name(f) + " is curved");
    has_facet[f] = true;
  }
  ExactPolytope poly = exact_hull(corners, path);
  for (int f = 0; f < 6; ++f) {
    for (const glm::dvec3& x : samples[f])
      for (const PolytopeFacet& facet : poly.shape.facets)
        if (plane_distance(facet, x) > tol)
          not_convex(path, "face " + face_name(f) + " leaves the convex hull of the corner images");
    if (!has_facet[f]) continue;
    bool placed = false;
    for (PolytopeFacet& facet : poly.shape.facets) {
      if (!std::all_of(samples[f].begin(), samples[f].end(),
                       [&](const glm::dvec3& x) { return std::abs(plane_distance(facet, x)) <= tol; }))
        continue;
      if (facet.face < 0) facet.face = f;
      placed = true;
      break;
    }
    if (!placed) not_convex(path, "face " + face_name(f) + " lies inside the convex hull of the corner images");
  }
  for (const PolytopeFacet& facet : poly.shape.facets)
    if (facet.face < 0) not_convex(path, "a facet of the convex hull of the corner images is no parameter face");
  return poly;
}

}  // namespace oracle

void check_exact_applicable(const Solid& solid, const std::string& path) {
  oracle::build_exact_polytope(solid, path);
}

Polytope solid_polytope(const Solid& solid, const std::string& path) {
  return oracle::build_exact_polytope(solid, path).shape;
}

}  // namespace tpps
