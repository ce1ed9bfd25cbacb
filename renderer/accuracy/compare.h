#pragma once
// Judging one segment: a method's SegmentHit against the reference (exact) one, with the
// tolerances stated once here so reports, the stability table and the tests agree.
#include <functional>
#include <vector>

#include "renderer/oracle/polytope.h"
#include "renderer/geometry/segment_hit.h"

namespace tpps {

/// The stated tolerances.
/// - ε (perturbation radius) = ambiguous_ulps · 2⁻²³ · S, S = max |coordinate| of the
///   solid's vertices and the segment's endpoints: a few float32 ulps of the scene size —
///   what rounding P, Q and the solid to float32 and a few float32 operations make.
/// - A touch (a chord no longer than depth_relative · the solid's diameter) equals a miss,
///   on both sides.
/// - A mismatch is a hit/miss disagreement, a different solid, or both hit and |Δt_in| or
///   |Δt_out| times |Q − P| above depth_relative · the solid's diameter.
/// - A mismatch is ambiguous only when the exact answer itself changes under perturbations
///   of P and Q by ε (the oracle evaluated on 404 perturbed segments, and 12 more tilted to
///   cross a plane the segment lies in at the method's entry and exit) and one of the perturbed
///   answers agrees with the method (for depth: its t lies within the perturbed answers'
///   range, widened by the depth tolerance); otherwise it is wrong, however close to an edge.
struct Tolerance {
  double ambiguous_ulps = 8.0;
  double depth_relative = 1e-4;
};

/// The reference answers (the exact oracle) for segments near the judged one; compare_hit
/// evaluates it on perturbed copies of a mismatching segment.
using ReferenceFn = std::function<std::vector<SegmentHit>(const std::vector<Segment>&)>;

/// The exact oracle over the solids of a scene (nearest hit, `solid` set to its index).
ReferenceFn exact_reference(const std::vector<Solid>& solids);

/// Copies of `segment` with P and/or Q moved by at most `epsilon`: both ends shifted along
/// ±x, ±y, ±z and the eight diagonals; along ±x, ±y, ±z also each end alone and the two ends
/// to opposite sides, tilted so that the segment crosses any plane it lay in at t = k/64
/// (404 segments), and at each t of `crossings` in (0, 1) (six more each).
std::vector<Segment> perturbed_segments(const Segment& segment, double epsilon,
                                        const std::vector<double>& crossings = {});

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

/// Judges `method` against `reference` for `segment`. `polytopes` are all solids of the
/// scene (hits carry the solid index; they give the sizes); `reference_at` decides whether a
/// mismatch is ambiguous (see Tolerance).
Comparison compare_hit(const SegmentHit& method, const SegmentHit& reference, const Segment& segment,
                       const std::vector<Polytope>& polytopes, const Tolerance& tol, const ReferenceFn& reference_at);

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
