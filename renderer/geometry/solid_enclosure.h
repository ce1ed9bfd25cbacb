#pragma once
// Certified enclosures of a solid over parameter boxes (interval arithmetic, expr/interval.h),
// and the two searches built on them: a box that provably holds M over a region, and a
// best-first branch and bound that decides whether a linear form of the weights stays below a
// limit — proving it, or finding a point where it does not. The sample grids (solid_checks.h,
// face_planes.h) give lower bounds and candidates; these make their answers guarantees.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "renderer/core/stop_token.h"
#include "renderer/expr/polynomial.h"
#include "renderer/expr/tape.h"
#include "renderer/geometry/solid_checks.h"
#include "renderer/scene/scene.h"

namespace tpps {

/// Ranges of u, v, w; a parameter face has one range a point (0 or 1).
struct ParamBox {
  expr::Interval range[3];
  /// The unit cube, or parameter face `face` (0..5 = u=0, u=1, v=0, v=1, w=0, w=1).
  static ParamBox cube();
  static ParamBox face(int face);
  glm::dvec3 centre() const;
};

/// g(u,v,w) = constant + Σ coeff[i]·f_i(u,v,w), f_i the solid's weights. Every quantity the
/// facts need is one: a coordinate of M (coeff = P_i's coordinate), the signed distance of M
/// to a plane (coeff = n·P_i − offset, using Σ f_i = 1), the weight sum minus 1.
/// The coefficients are intervals so that computing them (P_i − origin, n·P_i − offset) can
/// round outward too.
struct LinearForm {
  std::vector<expr::Interval> coeff;
  double constant = 0.0;
};

/// The weights of one solid and their derivatives, compiled once for interval evaluation.
class SolidEnclosure {
 public:
  explicit SolidEnclosure(const Solid& solid);

  /// The weights over one box and at its centre; the derivatives too once asked for (the
  /// natural enclosure often settles a box without them, for a fraction of the cost).
  struct Values {
    std::vector<expr::Interval> weight_regs, centre_regs, regs;
    bool with_derivatives = false;
    bool defined = false;  // every operation defined on the whole box (mean-value form sound)
  };
  void evaluate(const ParamBox& box, Values& out) const;
  /// Adds the derivatives over the same box to `out` (after evaluate).
  void add_derivatives(const ParamBox& box, Values& out) const;
  /// The natural interval extension of g over the box (no derivatives needed).
  expr::Interval natural(const LinearForm& g, const Values& v) const;

  /// An enclosure of `g` over the box whose values are `v`: the natural interval extension,
  /// once derivatives are in `v` intersected with the mean-value form g(c) + Σ_k ∂g/∂k(box)·(box_k − c_k) (exact for
  /// affine weights; second order in the box width), the latter only where it is sound.
  expr::Interval enclose(const LinearForm& g, const ParamBox& box, const Values& v) const;
  /// An enclosure of g at the box's centre (a point value, rounding included).
  expr::Interval at_centre(const LinearForm& g, const Values& v) const;
  /// An enclosure of ∂g/∂(u, v or w: `var`) over the box; entire() where it is not sound
  /// (an operation undefined somewhere on the box, or a weight using sign()).
  expr::Interval derivative(const LinearForm& g, int var, const Values& v) const;

  /// Box evaluations so far (each search's cost; the tests read it).
  std::int64_t evaluations() const { return evaluations_; }
  std::size_t weight_count() const { return weight_slots_.size(); }

  /// g expanded as a polynomial in u, v, w and atoms (expr/polynomial.h), when every weight it
  /// uses expands: exact up to the carried rounding bound, so identities that intervals cannot
  /// see hold in it.
  std::optional<expr::Polynomial> polynomial(const LinearForm& g) const;
  /// The bound on |p| over [0,1]³ (its norm, rounding included).
  double polynomial_bound(const expr::Polynomial& p) const { return p.norm(atoms_) + p.error; }
  /// An enclosure of p over parameter face `face`.
  expr::Interval polynomial_range(const expr::Polynomial& p, int face) const {
    const ParamBox b = ParamBox::face(face);
    return expr::enclose(p, b.range, atoms_);
  }
  /// p on parameter face `face`.
  expr::Polynomial on_face(const expr::Polynomial& p, int face) const {
    return expr::restrict_to(p, face / 2, face & 1, atoms_);
  }

 private:
  expr::Tape tape_;            // weights and derivatives, over boxes
  expr::Tape centre_tape_;     // weights only, at box centres
  std::vector<int> weight_slots_, centre_slots_;
  std::vector<std::array<int, 3>> derivative_slots_;
  mutable expr::AtomTable atoms_;
  std::vector<std::optional<expr::Polynomial>> polynomials_;  // per weight
  bool mean_value_ok_ = true;  // false when a weight uses sign() (a jump: no mean value)
  mutable std::int64_t evaluations_ = 0;
};

/// The coordinate forms of M: x, y, z about `origin` (Σ (P_i − origin)·f_i + origin), so a
/// solid far from the origin keeps its enclosures tight.
std::array<LinearForm, 3> coordinate_forms(const Solid& solid, const glm::dvec3& origin);

/// A box that provably holds M(region): `at_least` (what the caller knows M reaches, e.g. its
/// sampled box with a margin) grown by the enclosures of the boxes of a breadth-first
/// subdivision of `region`, refined until each lies inside `at_least` or `budget` boxes were
/// evaluated. Polls `stop`.
Bounds enclosing_box(const SolidEnclosure& e, const std::array<LinearForm, 3>& m, const ParamBox& region,
                     const Bounds& at_least, int budget, const gl::StopToken& stop = {});

/// The answer of a bound search.
struct BoundSearch {
  enum class Verdict { Holds, Fails, Undecided } verdict = Verdict::Undecided;
  glm::dvec3 witness{0.0};   // Fails: a (u, v, w) where g > limit for certain
  double value = 0.0;        // Fails: g there (lower bound); Undecided: the largest upper bound left
  int boxes = 0;             // boxes evaluated
};

/// Decides whether g ≤ limit on all of `region`: best-first subdivision on the enclosures'
/// upper bounds, with the monotonicity test (where ∂g/∂k has one sign on a box, its maximum
/// lies on that side: the box shrinks to it — for multilinear weights down to a corner). Holds when every remaining box is provably ≤ limit; Fails at the first box
/// centre where g's enclosure lies above limit; Undecided after `budget` boxes. Polls `stop`.
BoundSearch max_at_most(const SolidEnclosure& e, const LinearForm& g, const ParamBox& region, double limit, int budget,
                        const gl::StopToken& stop = {});

}  // namespace tpps
