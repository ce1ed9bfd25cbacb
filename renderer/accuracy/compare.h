#pragma once
// Judging one segment: a method's SegmentHit against the reference (exact) one, with the
// tolerances stated once here so reports, the stability table and the tests agree.
#include <vector>

#include "renderer/oracle/polytope.h"
#include "renderer/segment_hit.h"

namespace tpps {

/// The stated tolerances.
/// - ε (ambiguity radius) = ambiguous_ulps · 2⁻²³ · S, S = max |coordinate| of the solid's
///   vertices and the segment's endpoints: a few float32 ulps of the scene size.
/// - A mismatch is a hit/miss disagreement, or both hit and |Δt_in| or |Δt_out| times
///   |Q − P| above depth_relative · the solid's diameter.
/// - A mismatch is ambiguous when the segment passes within ε of a polytope edge or an
///   endpoint lies within ε of its surface (float32 cannot decide), else wrong.
struct Tolerance {
  double ambiguous_ulps = 8.0;
  double depth_relative = 1e-4;
};

enum class Verdict { Agree, Ambiguous, Wrong };

/// What compare_hit found for one segment.
struct Comparison {
  Verdict verdict = Verdict::Agree;
  bool non_finite = false;  // the method reported a hit with NaN/Inf t
  bool both_hit = false;
  bool hole = false;        // reference hits, method misses
  bool spurious = false;    // method hits, reference misses
  bool depth_off = false;   // both hit, beyond the depth tolerance
  double t_error = 0.0;     // max(|Δt_in|, |Δt_out|) when both hit and finite
  double epsilon = 0.0;     // ε used for this segment
};

/// ε for `segment` against `polytope`.
double ambiguity_epsilon(const Polytope& polytope, const Segment& segment, const Tolerance& tol);

/// True when `segment` passes within ε of an edge or an endpoint within ε of the surface.
bool near_boundary(const Polytope& polytope, const Segment& segment, double epsilon);

/// Judges `method` against `reference` for `segment`. `polytopes` are all solids of the
/// scene (hits carry the solid index); near any boundary counts as ambiguous.
Comparison compare_hit(const SegmentHit& method, const SegmentHit& reference, const Segment& segment,
                       const std::vector<Polytope>& polytopes, const Tolerance& tol);

}  // namespace tpps

namespace tpps {

/// Counts over many comparisons; wrong ones are split by cause.
struct Tally {
  long segments = 0, agree = 0, ambiguous = 0, wrong = 0;
  long wrong_holes = 0, wrong_spurious = 0, wrong_depth = 0;  // depth: also solid mix-ups
  long non_finite = 0, both_hit = 0;
  double max_t_error = 0.0;  // over segments both hit (finite)
  void add(const Comparison& c);
};

}  // namespace tpps
