#pragma once
// The exact twin of Polytope: corner images and facet planes as GMP rationals, built from
// the double inputs without rounding. Internal to the oracle and its tests.
#include <string>
#include <vector>

#include <gmpxx.h>

#include "renderer/oracle/polytope.h"

namespace tpps::oracle {

/// A point with rational coordinates.
struct ExactPoint {
  mpq_class x, y, z;
};

/// The half-space a·x + b·y + c·z + d <= 0 (the solid's side), coefficients exact.
struct ExactPlane {
  mpq_class a, b, c, d;
};

/// Exact vertices and facet planes (same order as shape.vertices / shape.facets).
struct ExactPolytope {
  std::vector<ExactPoint> vertices;
  std::vector<ExactPlane> planes;
  Polytope shape;
};

/// The exact images of the 8 parameter-cube corners, Σ Pᵢ·fᵢ(corner) in rationals (the
/// weights evaluated in double at the corner: exact for the presets' 0/±1 weights).
/// Corner k has u = k&1, v = (k>>1)&1, w = (k>>2)&1.
std::vector<ExactPoint> exact_corners(const Solid& solid);

/// The convex hull of `points` (CGAL, exact): distinct vertices, one plane per facet
/// (coplanar hull triangles merged), facet vertex lists and true edges. Facet faces are
/// left at -1. Throws UserError(path, ..., "not_renderable") when the points are coplanar.
ExactPolytope exact_hull(const std::vector<ExactPoint>& points, const std::string& path);

/// Decides whether `solid` is convex and faceted (docs: check_exact_applicable) and
/// returns its exact polytope with each facet's parameter face filled in.
ExactPolytope build_exact_polytope(const Solid& solid, const std::string& path);

/// The double nearest to q (ties away from zero); mpq_class::get_d truncates instead.
double nearest_double(const mpq_class& q);

}  // namespace tpps::oracle
