#pragma once
// Interval arithmetic with outward rounding over the weight-expression language: a guaranteed
// enclosure of every value an expression takes over a box of (u, v, w). Certified facts about a
// solid (its bounds, flat faces, convexity, the weight sum; renderer/geometry/solid_enclosure.h)
// are built on it instead of on samples, which miss what lies between them.
//
// Rounding: every endpoint computed in round-to-nearest is moved outward — by one ulp for the
// correctly rounded operations (+ − × ÷ sqrt), by two for the libm functions (glibc's sin, cos,
// tan, asin, acos, atan, exp, log and pow are within 1 ulp) — so the true real-number range of
// the expression over the box lies inside the result. A value undefined in double (sqrt of a
// negative, log of one, asin beyond ±1, a negative base to a fractional power) is left out: the
// enclosure covers the points where the expression is defined — every subexpression has a
// value there; min/max of an undefined operand (which std::fmin would skip) count as undefined.
// Numbers are taken at their double value, and so are constant subexpressions that
// Tape folds (what every evaluation in the project, the GPU's aside, computes).
#include "renderer/expr/expr.h"

namespace tpps::expr {

/// A closed interval [lo, hi]; lo > hi (or NaN) is the empty set. Endpoints may be ±inf.
struct Interval {
  double lo = 0.0, hi = 0.0;
  /// The interval holding just `x`.
  static Interval point(double x) { return {x, x}; }
  /// Every real number.
  static Interval entire();
  /// No value (where an expression is undefined everywhere on the box).
  static Interval empty();
  bool is_empty() const { return !(lo <= hi); }
  bool contains(double x) const { return lo <= x && x <= hi; }
  double width() const { return hi - lo; }
  double mid() const;
  /// Largest |x| over the interval.
  double magnitude() const;
};

/// The smallest interval holding both.
Interval hull(Interval a, Interval b);
/// The common part (empty when they are disjoint).
Interval intersect(Interval a, Interval b);

/// Moves both endpoints outward by `ulps` units in the last place.
Interval widen(Interval a, int ulps = 1);

/// An enclosure of the binary Op (Add, Sub, Mul, Div, Pow) over a × b.
Interval apply_interval(Op op, Interval a, Interval b);
/// An enclosure of `func` over a (× b for min, max, pow).
Interval apply_interval(Func func, Interval a, Interval b = {});
/// −a (exact).
Interval negate(Interval a);

/// Whether the operation (a Call when op is Op::Call, else the Op) is defined and finite at every
/// point of a (× b): no square root or logarithm of a negative, no asin/acos beyond ±1, no
/// division by an interval holding 0, no fractional power of a negative base, no tangent pole,
/// no overflow. Mean-value enclosures (solid_enclosure.h) are sound only on such boxes.
bool defined_everywhere(Op op, Func func, Interval a, Interval b, Interval result);

/// An enclosure of `node` over the box u ∈ box[0], v ∈ box[1], w ∈ box[2], evaluated by
/// recursion on the tree (no sharing); Tape::eval_box is the fast path for many boxes.
Interval eval_interval(const Node& node, const Interval (&box)[3]);

}  // namespace tpps::expr
