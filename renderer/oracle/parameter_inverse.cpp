#include "renderer/oracle/parameter_inverse.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace tpps::oracle {

ParameterInverse::ParameterInverse(const Solid& solid) : solid_(solid) {
  for (const expr::NodePtr& f : solid.weights)
    derivatives_.push_back({expr::derivative(f, 0), expr::derivative(f, 1), expr::derivative(f, 2)});
  for (const glm::dvec3& p : solid.points) scale_ = std::max({scale_, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
}

glm::dvec3 ParameterInverse::point(const glm::dvec3& uvw, glm::dvec3 (*jacobian)[3]) const {
  glm::dvec3 m(0.0);
  if (jacobian) (*jacobian)[0] = (*jacobian)[1] = (*jacobian)[2] = glm::dvec3(0.0);
  for (std::size_t i = 0; i < solid_.points.size(); ++i) {
    m += solid_.points[i] * expr::eval(*solid_.weights[i], uvw.x, uvw.y, uvw.z);
    if (!jacobian) continue;
    for (int k = 0; k < 3; ++k)
      (*jacobian)[k] += solid_.points[i] * expr::eval(*derivatives_[i][k], uvw.x, uvw.y, uvw.z);
  }
  return m;
}

namespace {
// Solves the n×n system A·x = b (n <= 3) by Gaussian elimination with pivoting; false if
// singular.
bool solve_small(int n, double (&a)[3][3], double (&b)[3], double (&x)[3]) {
  for (int c = 0; c < n; ++c) {
    int pivot = c;
    for (int r = c + 1; r < n; ++r)
      if (std::abs(a[r][c]) > std::abs(a[pivot][c])) pivot = r;
    if (!(std::abs(a[pivot][c]) > 0.0)) return false;
    std::swap(a[c], a[pivot]);
    std::swap(b[c], b[pivot]);
    for (int r = c + 1; r < n; ++r) {
      const double f = a[r][c] / a[c][c];
      for (int k = c; k < n; ++k) a[r][k] -= f * a[c][k];
      b[r] -= f * b[c];
    }
  }
  for (int r = n - 1; r >= 0; --r) {
    double s = b[r];
    for (int k = r + 1; k < n; ++k) s -= a[r][k] * x[k];
    x[r] = s / a[r][r];
  }
  return true;
}
}  // namespace

// Damped Gauss-Newton from uvw; returns the final residual length.
double ParameterInverse::solve(const glm::dvec3& x, const bool (&free)[3], glm::dvec3& uvw) const {
  int vars[3], n = 0;
  for (int k = 0; k < 3; ++k)
    if (free[k]) vars[n++] = k;
  glm::dvec3 jac[3];
  glm::dvec3 r = point(uvw, &jac) - x;
  double residual = glm::length(r);
  const double target = 1e-15 * scale_;
  for (int iter = 0; iter < 60 && residual > target; ++iter) {
    double a[3][3] = {}, b[3] = {}, step[3] = {};
    double trace = 0.0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) a[i][j] = glm::dot(jac[vars[i]], jac[vars[j]]);
      b[i] = -glm::dot(jac[vars[i]], r);
      trace += a[i][i];
    }
    for (int i = 0; i < n; ++i) a[i][i] += 1e-12 * trace + 1e-300;
    if (!solve_small(n, a, b, step)) break;
    bool improved = false;
    for (double scale = 1.0; scale > 1e-3 && !improved; scale *= 0.5) {
      glm::dvec3 trial = uvw;
      for (int i = 0; i < n; ++i) trial[vars[i]] = std::clamp(uvw[vars[i]] + scale * step[i], 0.0, 1.0);
      glm::dvec3 trial_jac[3];
      const glm::dvec3 trial_r = point(trial, &trial_jac) - x;
      if (glm::length(trial_r) < residual) {
        improved = true;
        uvw = trial;
        r = trial_r;
        residual = glm::length(r);
        std::copy(std::begin(trial_jac), std::end(trial_jac), std::begin(jac));
      }
    }
    if (!improved) break;
  }
  return residual;
}

glm::dvec3 ParameterInverse::invert(const glm::dvec3& x, int face) const {
  bool free[3] = {true, true, true};
  glm::dvec3 base(0.5);
  if (face >= 0) {
    free[face / 2] = false;
    base[face / 2] = face & 1;
  }
  glm::dvec3 best = base;
  double best_residual = solve(x, free, best);
  // A poor result from the centre (a fold or a collapsed parameter): try a grid of seeds.
  for (int seed = 0; seed < 27 && best_residual > 1e-10 * scale_; ++seed) {
    glm::dvec3 uvw = base;
    const double grid[3] = {0.1, 0.5, 0.9};
    for (int k = 0, s = seed; k < 3; ++k, s /= 3)
      if (free[k]) uvw[k] = grid[s % 3];
    const double residual = solve(x, free, uvw);
    if (residual < best_residual) best_residual = residual, best = uvw;
  }
  return best;
}

}  // namespace tpps::oracle
