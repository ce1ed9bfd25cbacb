#pragma once
// A bounded 3×3 nonlinear solver for the curvilinear reference: Newton where it helps,
// Levenberg–Marquardt where the Jacobian is singular or the Newton step does not reduce the
// residual, every iterate projected onto a box.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <glm/vec3.hpp>

namespace tpps::reference::detail {

struct SolveResult {
  glm::dvec3 z{0.0};
  double residual = 0.0;
  int iterations = 0;
  bool converged = false;
};

inline glm::dvec3 clamp_box(const glm::dvec3& z, const glm::dvec3& lo, const glm::dvec3& hi) {
  return glm::clamp(z, lo, hi);
}

/// Solves r(z) = 0 for z ∈ [lo, hi]. f(z, r, J) fills r and J (columns ∂r/∂z_k) and returns
/// false when they are not finite. Converged when |r| ≤ tol. Iterates until |r| ≤ stop (0:
/// to the rounding floor — needed at tangent contacts, where a residual ε still leaves the
/// point √ε off), max_iterations, or when no step (Newton, or LM up to λ = 1e12; once
/// |r| ≤ tol only Newton) reduces |r|.
template <class F>
SolveResult solve3(F&& f, glm::dvec3 z, const glm::dvec3& lo, const glm::dvec3& hi, double tol,
                   int max_iterations, double stop = -1.0) {
  if (stop < 0.0) stop = tol;
  SolveResult res;
  z = clamp_box(z, lo, hi);
  glm::dvec3 r;
  glm::dmat3 J;
  if (!f(z, r, J)) {
    res.z = z;
    res.residual = INFINITY;
    return res;
  }
  double norm = glm::length(r);
  double lambda = 1e-6;
  for (int it = 0; it < max_iterations && norm > stop; ++it) {
    res.iterations = it + 1;
    glm::dvec3 z1(0.0), r1(0.0);
    glm::dmat3 J1(0.0);
    double n1 = INFINITY;
    bool accepted = false, newton_tried = false;
    // Newton step when J is well-conditioned enough to invert.
    const double det = glm::determinant(J);
    const double colscale = glm::length(J[0]) * glm::length(J[1]) * glm::length(J[2]);
    if (std::abs(det) > 1e-13 * colscale && colscale > 0.0) {
      z1 = clamp_box(z - glm::inverse(J) * r, lo, hi);
      newton_tried = true;
      if (f(z1, r1, J1)) {
        n1 = glm::length(r1);
        accepted = n1 < norm;
      }
    }
    // Levenberg–Marquardt otherwise: (JᵀJ + λ·(diag(JᵀJ) + μ)) δ = Jᵀr.
    if (!accepted && newton_tried && norm <= tol) break;  // converged: at the rounding floor
    if (!accepted) {
      const glm::dmat3 JtJ = glm::transpose(J) * J;
      const glm::dvec3 g = glm::transpose(J) * r;
      const double mu = 1e-30 + 1e-16 * (JtJ[0][0] + JtJ[1][1] + JtJ[2][2]);
      for (; lambda <= 1e12; lambda *= 10.0) {
        glm::dmat3 A = JtJ;
        for (int k = 0; k < 3; ++k) A[k][k] += lambda * (JtJ[k][k] + mu);
        const double dA = glm::determinant(A);
        if (!(std::abs(dA) > 0.0) || !std::isfinite(dA)) continue;
        z1 = clamp_box(z - glm::inverse(A) * g, lo, hi);
        if (!f(z1, r1, J1)) continue;
        n1 = glm::length(r1);
        if (n1 < norm) {
          accepted = true;
          lambda = std::max(lambda * 0.1, 1e-12);
          break;
        }
      }
      if (!accepted) break;  // stalled: a local minimum of |r| (or the box boundary)
    }
    const bool tiny_step = glm::length(z1 - z) <= 1e-17 * (1.0 + glm::length(z));
    z = z1;
    r = r1;
    J = J1;
    norm = n1;
    if (tiny_step) break;
  }
  res.z = z;
  res.residual = norm;
  res.converged = norm <= tol;
  return res;
}

}  // namespace tpps::reference::detail
