#pragma once
// (u, v, w) of a point of the solid: the oracle knows where a segment crosses a facet
// exactly, and reports the parameters there by inverting the point equation in double.
#include <array>
#include <vector>

#include <glm/vec3.hpp>

#include "renderer/scene/scene.h"

namespace tpps::oracle {

/// Inverts M(u, v, w) = x by damped Gauss-Newton with the analytic Jacobian (expr
/// derivatives), parameters kept in [0, 1]. Precision: the residual |M(uvw) − x| reaches
/// double rounding (~1e-15 of the scene size) for the presets; where the parametrization
/// collapses (the tetrahedron's v=0 edge, w=1 apex) the free parameter is arbitrary and any
/// value with a small residual is returned.
class ParameterInverse {
 public:
  explicit ParameterInverse(const Solid& solid);
  /// Parameters of x on parameter face `face` (0..5: that parameter fixed at 0 or 1), or
  /// anywhere in the solid for face -1.
  glm::dvec3 invert(const glm::dvec3& x, int face) const;

 private:
  double solve(const glm::dvec3& x, const bool (&free)[3], glm::dvec3& uvw) const;
  glm::dvec3 point(const glm::dvec3& uvw, glm::dvec3 (*jacobian)[3]) const;

  const Solid& solid_;
  std::vector<std::array<expr::NodePtr, 3>> derivatives_;  // ∂fᵢ/∂u, ∂v, ∂w per point
  double scale_ = 1.0;
};

}  // namespace tpps::oracle
