#pragma once
// Exact clipping of a segment P→Q (double endpoints, taken as exact rationals) against the
// facet half-spaces of an ExactPolytope. Internal to the oracle and its tests.
#include <gmpxx.h>

#include "renderer/oracle/exact_polytope.h"

namespace tpps::oracle {

/// The exact inside-interval [t_in, t_out] ⊆ [0, 1] of a segment; t_in == t_out when it
/// only touches. facet_in/out: the facet crossed there, -1 when the segment starts (ends)
/// strictly inside the solid. Ties (vertex, edge) pick the lowest facet index.
struct ExactClip {
  bool hit = false;
  mpq_class t_in, t_out;
  int facet_in = -1, facet_out = -1;
};

/// A polytope ready for many clips: a double bounding sphere rejects far misses (with a
/// margin far above double rounding) before any rational arithmetic.
class SegmentClipper {
 public:
  explicit SegmentClipper(ExactPolytope polytope);
  /// The exact answer for the segment p→q, t ∈ [0, 1].
  ExactClip clip(const glm::dvec3& p, const glm::dvec3& q) const;
  const ExactPolytope& polytope() const { return polytope_; }

 private:
  ExactPolytope polytope_;
  glm::dvec3 centre_{0.0};
  double radius_ = 0.0;
};

}  // namespace tpps::oracle
