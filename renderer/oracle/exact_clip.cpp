// Exact segment clipping: for each facet plane n·x + d <= 0, along N(t) = P + t·(Q − P)
// the value is α + β·t with α = n·P + d, β = n·(Q − P); entering facets (β < 0) raise
// t_in to −α/β, leaving ones (β > 0) lower t_out. All in GMP rationals.
#include "renderer/oracle/exact_clip.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace tpps::oracle {

SegmentClipper::SegmentClipper(ExactPolytope polytope) : polytope_(std::move(polytope)) {
  const auto& v = polytope_.shape.vertices;
  for (const glm::dvec3& x : v) centre_ += x;
  centre_ /= static_cast<double>(v.size());
  for (const glm::dvec3& x : v) radius_ = std::max(radius_, glm::length(x - centre_));
}

namespace {
double max_abs(const glm::dvec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }

// The segment's endpoint lies on some facet plane (it is in the solid): that facet, or -1.
int facet_through(const ExactPolytope& poly, const mpq_class (&x)[3]) {
  for (std::size_t i = 0; i < poly.planes.size(); ++i) {
    const ExactPlane& f = poly.planes[i];
    if (f.a * x[0] + f.b * x[1] + f.c * x[2] + f.d == 0) return static_cast<int>(i);
  }
  return -1;
}
}  // namespace

ExactClip SegmentClipper::clip(const glm::dvec3& p, const glm::dvec3& q) const {
  ExactClip out;
  {  // Far misses: the segment stays outside the bounding sphere by far more than rounding.
    const glm::dvec3 d = q - p;
    const double dd = glm::dot(d, d);
    const double s = dd > 0.0 ? std::clamp(glm::dot(centre_ - p, d) / dd, 0.0, 1.0) : 0.0;
    const double margin = 1e-9 * (radius_ + max_abs(p) + max_abs(q) + max_abs(centre_));
    if (glm::length(p + s * d - centre_) > radius_ + margin) return out;
  }
  const mpq_class P[3] = {mpq_class(p.x), mpq_class(p.y), mpq_class(p.z)};
  const mpq_class D[3] = {mpq_class(q.x) - P[0], mpq_class(q.y) - P[1], mpq_class(q.z) - P[2]};
  mpq_class lo(0), hi(1), alpha, beta, t;
  for (std::size_t i = 0; i < polytope_.planes.size(); ++i) {
    const ExactPlane& f = polytope_.planes[i];
    alpha = f.a * P[0] + f.b * P[1] + f.c * P[2] + f.d;
    beta = f.a * D[0] + f.b * D[1] + f.c * D[2];
    const int s = sgn(beta);
    if (s == 0) {
      if (alpha > 0) return out;  // parallel and outside
      continue;
    }
    t = -alpha / beta;
    const int facet = static_cast<int>(i);
    if (s < 0) {
      if (t > lo || (t == lo && out.facet_in < 0 && t == 0)) lo = t, out.facet_in = facet;
    } else if (t < hi || (t == hi && out.facet_out < 0 && t == 1)) {
      hi = t, out.facet_out = facet;
    }
    if (lo > hi) return out;
  }
  out.hit = true;
  // An endpoint on the boundary keeps the facet it lies on (a segment ending on a face).
  if (out.facet_in < 0 && lo == 0) out.facet_in = facet_through(polytope_, P);
  if (out.facet_out < 0 && hi == 1) {
    const mpq_class Q[3] = {P[0] + D[0], P[1] + D[1], P[2] + D[2]};
    out.facet_out = facet_through(polytope_, Q);
  }
  out.t_in = std::move(lo);
  out.t_out = std::move(hi);
  return out;
}

}  // namespace tpps::oracle
