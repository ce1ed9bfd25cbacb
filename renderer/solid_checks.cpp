#include "renderer/solid_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include "renderer/error.h"

namespace tpps {

glm::dvec3 evaluate_point(const Solid& solid, double u, double v, double w) {
  glm::dvec3 m(0.0);
  for (std::size_t i = 0; i < solid.points.size(); ++i)
    m += solid.points[i] * expr::eval(*solid.weights[i], u, v, w);
  return m;
}

namespace {
constexpr int kGrid = 8;  // (kGrid+1)^3 parameter samples, corners and faces included

double grid(int i) { return static_cast<double>(i) / kGrid; }
}  // namespace

void check_weights_sum_to_one(const Solid& solid, const std::string& path) {
  for (int a = 0; a <= kGrid; ++a)
    for (int b = 0; b <= kGrid; ++b)
      for (int c = 0; c <= kGrid; ++c) {
        double u = grid(a), v = grid(b), w = grid(c);
        double sum = 0.0, magnitude = 0.0;
        for (const auto& f : solid.weights) {
          double x = expr::eval(*f, u, v, w);
          sum += x;
          magnitude += std::abs(x);
        }
        if (!std::isfinite(sum) || std::abs(sum - 1.0) > 1e-9 * std::max(1.0, magnitude)) {
          char buf[200];
          std::snprintf(buf, sizeof buf,
                        "weights must sum to 1, but at (u,v,w) = (%g, %g, %g) they sum to %.17g",
                        u, v, w, sum);
          throw UserError(path + ".weights", buf);
        }
      }
}

void check_points_span_3d(const Solid& solid, const std::string& path) {
  const auto& p = solid.points;
  if (p.size() < 4)
    throw UserError(path + ".points", "a solid needs at least 4 points spanning 3D, got " +
                                          std::to_string(p.size()));
  // Greedy: farthest pair, farthest from their line, farthest from their plane.
  std::size_t i0 = 0, i1 = 0;
  double best = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      if (double d = glm::length(p[j] - p[i]); d > best) best = d, i0 = i, i1 = j;
  const double diameter = best;
  std::size_t i2 = 0;
  best = 0.0;
  glm::dvec3 e1 = p[i1] - p[i0];
  for (std::size_t i = 0; i < p.size(); ++i)
    if (double a = glm::length(glm::cross(e1, p[i] - p[i0])); a > best) best = a, i2 = i;
  glm::dvec3 n = glm::cross(e1, p[i2] - p[i0]);
  double volume = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    volume = std::max(volume, std::abs(glm::dot(n, p[i] - p[i0])));
  if (!(diameter > 0.0) || !(volume > 1e-12 * diameter * diameter * diameter))
    throw UserError(path + ".points",
                    "points do not span 3D (they are coincident, collinear or coplanar); a "
                    "solid needs four points not on one plane");
}

Bounds sampled_bounds(const Solid& solid) {
  constexpr int n = 16;
  Bounds b{glm::dvec3(INFINITY), glm::dvec3(-INFINITY)};
  for (int a = 0; a <= n; ++a)
    for (int c = 0; c <= n; ++c)
      for (int d = 0; d <= n; ++d) {
        glm::dvec3 m = evaluate_point(solid, double(a) / n, double(c) / n, double(d) / n);
        b.lo = glm::min(b.lo, m);
        b.hi = glm::max(b.hi, m);
      }
  glm::dvec3 margin = 0.05 * (b.hi - b.lo) + 1e-9;
  b.lo -= margin;
  b.hi += margin;
  return b;
}

Bounds face_bounds(const Solid& solid, int face) {
  constexpr int n = 32;
  Bounds b{glm::dvec3(INFINITY), glm::dvec3(-INFINITY)};
  const double c = face & 1;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double x = double(i) / n, y = double(j) / n;
      glm::dvec3 m = face < 2 ? evaluate_point(solid, c, x, y)
                              : face < 4 ? evaluate_point(solid, x, c, y) : evaluate_point(solid, x, y, c);
      b.lo = glm::min(b.lo, m);
      b.hi = glm::max(b.hi, m);
    }
  const Bounds whole = sampled_bounds(solid);
  glm::dvec3 margin = 0.1 * (b.hi - b.lo) + 1e-6 * glm::length(whole.hi - whole.lo) + 1e-12;
  b.lo -= margin;
  b.hi += margin;
  return b;
}

}  // namespace tpps
