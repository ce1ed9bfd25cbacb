#pragma once
// Weight expressions expanded symbolically as polynomials in u, v, w and in "atoms" — the
// subexpressions that are not polynomial (sin(u·π/2), exp(…), a division by a variable), each
// taken as one more variable, equal subtrees being the same atom. Intervals cannot see
// cancellation between terms (u·v − u·v, or the omitted weight 1 − u − v − f against f itself,
// are not 0 to them); the expansion can, so facts that hold by an identity — the flat top of
// the prism preset, whose weights u·v − w, 1 − v, (1 − u)·v, w cancel on it — are proved, up to
// a bound on the rounding of the coefficients that is carried along.
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "renderer/expr/expr.h"
#include "renderer/expr/interval.h"

namespace tpps::expr {

/// The atoms met so far, and a bound on each one's size over [0,1]³ (interval enclosure).
class AtomTable {
 public:
  /// The atom for `node` (a new one unless an equal subtree is one already), or -1 when its
  /// enclosure over the cube is unbounded.
  int index_of(const NodePtr& node);
  /// max(1, bound on |atom i| over [0,1]³): the weight of the atom in the norm below.
  double weight(int i) const { return weights_.at(static_cast<std::size_t>(i)); }
  std::size_t size() const { return atoms_.size(); }
  /// An enclosure of atom i over a box of (u, v, w).
  Interval range(int i, const Interval (&box)[3]) const { return eval_interval(*atoms_.at(static_cast<std::size_t>(i)), box); }

 private:
  std::vector<NodePtr> atoms_;
  std::vector<double> weights_;
};

/// Σ coefficient · u^a v^b w^c · atom₀^d …; a monomial is its exponents (u, v, w, atoms…),
/// trailing zeros dropped. `error` bounds Σ |coefficient error| · (the monomial's weight: the
/// product of its atoms' weights to their exponents), hence the value's error on [0,1]³.
struct Polynomial {
  std::map<std::vector<int>, double> terms;  // no zero coefficients
  double error = 0.0;

  /// Σ |coefficient| · monomial weight (rounded up): a bound on |p| over [0,1]³.
  double norm(const AtomTable& atoms) const;
};

/// Limits that keep the expansion small (a product of many sums grows fast).
inline constexpr int kMaxPolynomialDegree = 16;
inline constexpr std::size_t kMaxPolynomialTerms = 512;

/// The expansion of `node`, atoms registered in `atoms`; nothing when it would pass the limits
/// above or an atom is unbounded on the cube.
std::optional<Polynomial> to_polynomial(const NodePtr& node, AtomTable& atoms);

/// Σ cᵢ·pᵢ for constants cᵢ given with a radius of uncertainty (|true − given| ≤ radius).
Polynomial combine(const std::vector<std::pair<double, double>>& coeff_and_radius, const std::vector<Polynomial>& ps,
                   const AtomTable& atoms);

/// An enclosure of p over a box of (u, v, w): its monomials in interval arithmetic, the atoms by
/// their own enclosures, the carried rounding bound added — after cancellation, so tight where
/// intervals on the weights themselves are not.
Interval enclose(const Polynomial& p, const Interval (&box)[3], const AtomTable& atoms);

/// p with variable `var` (0..2) fixed at 0 or 1 (a parameter face), the rounding of the sums added.
Polynomial restrict_to(const Polynomial& p, int var, int value, const AtomTable& atoms);

}  // namespace tpps::expr
