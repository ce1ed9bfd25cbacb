// The inside test of the curvilinear reference: X is inside when M(u,v,w) = X has a solution
// in [0,1]³ (residual ≤ kInsideTol · scale), found by the bounded solver from the 8 nearest
// of 9³ parameter samples, then from 27 coarse seeds.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "renderer/geometry/solid_facts.h"
#include "renderer/reference/reference_detail.h"

namespace tpps::reference::detail {

namespace {
constexpr int kSamples = 8;   // (kSamples+1)³ parameter samples
constexpr int kNearest = 8;   // nearest samples tried as seeds
constexpr int kMaxIterations = 60;
}  // namespace

InsideTest::InsideTest(const SolidEval& eval, double scale) : eval_(eval), scale_(scale) {
  const FaceAnalysis faces = solid_facts(eval.solid(), false).faces;
  convex_faceted_ = faces.convex_faceted;
  for (const FacePlane& p : faces.planes) planes_.push_back(glm::dvec4(p.normal, p.offset));
  lo_ = glm::dvec3(INFINITY);
  hi_ = glm::dvec3(-INFINITY);
  for (int a = 0; a <= kSamples; ++a)
    for (int b = 0; b <= kSamples; ++b)
      for (int c = 0; c <= kSamples; ++c) {
        const glm::dvec3 uvw(double(a) / kSamples, double(b) / kSamples, double(c) / kSamples);
        const glm::dvec3 m = eval_.point(uvw);
        params_.push_back(uvw);
        points_.push_back(m);
        lo_ = glm::min(lo_, m);
        hi_ = glm::max(hi_, m);
      }
  // Grow the box: bulges between samples of a smooth solid stay well inside 10 % of the
  // diameter (the sagitta of a 1/8 arc is 2 % of its radius).
  const double grow = 0.1 * glm::length(hi_ - lo_) + kInsideTol * scale_;
  lo_ -= grow;
  hi_ += grow;
}

bool InsideTest::solve_from(const glm::dvec3& x, const glm::dvec3& seed, glm::dvec3& uvw) const {
  const bool need[3] = {true, true, true};
  auto f = [&](const glm::dvec3& z, glm::dvec3& r, glm::dmat3& J) {
    glm::dvec3 d[3];
    r = eval_.point_jacobian(z, d, need) - x;
    J = glm::dmat3(d[0], d[1], d[2]);
    return std::isfinite(r.x + r.y + r.z) && std::isfinite(glm::determinant(J) + J[0][0] + J[1][1] + J[2][2]);
  };
  const SolveResult res = solve3(f, seed, glm::dvec3(0.0), glm::dvec3(1.0), kInsideTol * scale_, kMaxIterations);
  uvw = res.z;
  return res.converged;
}

bool InsideTest::inside(const glm::dvec3& x, glm::dvec3* uvw_out) const {
  if (glm::any(glm::lessThan(x, lo_)) || glm::any(glm::greaterThan(x, hi_))) return false;
  if (convex_faceted_) {  // exact up to rounding: the face planes
    for (const glm::dvec4& p : planes_)
      if (glm::dot(glm::dvec3(p), x) - p.w > kInsideTol * scale_) return false;
    if (!uvw_out) return true;
  }
  // The nearest samples first (deterministic: ties broken by index).
  std::vector<std::pair<double, int>> order(points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const glm::dvec3 d = points_[i] - x;
    order[i] = {glm::dot(d, d), static_cast<int>(i)};
  }
  const int k = std::min<int>(kNearest, static_cast<int>(order.size()));
  std::partial_sort(order.begin(), order.begin() + k, order.end());
  glm::dvec3 uvw(0.0);
  for (int i = 0; i < k; ++i)
    if (solve_from(x, params_[order[i].second], uvw)) {
      if (uvw_out) *uvw_out = uvw;
      return true;
    }
  if (convex_faceted_) {  // inside by the planes; the parameters are best effort
    solve_from(x, params_[order[0].second], uvw);
    if (uvw_out) *uvw_out = uvw;
    return true;
  }
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c)
        if (solve_from(x, glm::dvec3((2 * a + 1) / 6.0, (2 * b + 1) / 6.0, (2 * c + 1) / 6.0), uvw)) {
          if (uvw_out) *uvw_out = uvw;
          return true;
        }
  return false;
}

}  // namespace tpps::reference::detail
