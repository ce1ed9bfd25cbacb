#pragma once
// Judging one segment's answer from a GPU method against the Embree peer, with an
// ambiguity band that does not hide errors:
// - τ (depth tolerance, world distance along the segment) = depth_ulps · 2⁻²³ · S, where S
//   is the size the method must represent in float32: max |coordinate| of P, Q and the
//   solid's box, measured from the box centre for the methods that shift coordinates there
//   (all but newton-fd, api.md) and from the origin for newton-fd. 64 ulps: t is a float32
//   in [0,1] (ulp ≤ 2⁻²⁴), the shaders converge to a residual of 2·10⁻⁷·(|P| + |Q|) (about
//   4 ulps of S) and accept t within 10⁻⁶ of the ends (8 ulps of |Q − P| ≤ 2S); 64 covers
//   those with a factor ≥ 4 and is still 8·10⁻⁶ of the scene.
// - A touch (an inside-interval shorter than τ) equals a miss, for the method and the peer.
//   Answers whose chords, touches kept, are as many and agree within τ at both ends agree: a chord 1.02 τ
//   long against the same chord 0.98 τ long is the same answer on either side of the
//   threshold (a thin solid about τ thick), not a hole or a spurious hit. A miss against a
//   chord of τ or longer stays a mismatch.
// - A mismatch (hit vs miss, or first entry or last exit more than τ apart) is ambiguous
//   only when the peer's own answer changes when P and Q move by ε in 8 ways (±2 directions
//   across the segment, 2 tilts, ±along it) AND the method's answer lies in the envelope of
//   those perturbed answers (± τ). ε = perturb_ulps · 2⁻²³ · S_P (S_Q for Q; the same
//   magnitudes as τ), and for tessellated solids at least twice the peer's chord tolerance
//   (its own error). Every other mismatch is wrong: a hole, a spurious hit, or a depth error.
// - A segment on which the peer itself found a parity defect (a lone crossing: the float32
//   traversal passed within reach of a vertex or edge and reported one face of it) is
//   undecided: it is judged by the perturbed answers alone (those without a defect).
#include <string>
#include <vector>

#include "renderer/scene/methods.h"
#include "renderer/peer/embree_peer.h"
#include "renderer/geometry/segment_hit.h"

namespace tpps::peer {

struct JudgeTolerance {
  double depth_ulps = 64.0;
  double perturb_ulps = 8.0;
};

enum class PeerVerdict { Agree, Ambiguous, Wrong };

/// A segment's answer reduced to what a pixel shows: hit, first entry, last exit (touches
/// dropped).
struct Summary {
  bool hit = false;
  double t_in = 0.0, t_out = 0.0;
  int intervals = 0;
};

struct PeerComparison {
  PeerVerdict verdict = PeerVerdict::Agree;
  bool hole = false, spurious = false, depth_off = false, non_finite = false;
  double error = 0.0;  // max(|Δt_in|, |Δt_out|)·|Q − P| when both hit (world)
  double tau = 0.0;
  Summary peer, method;
};

/// τ for `segment` traced by `method` (see above).
double depth_tolerance(const EmbreePeer& peer, const Segment& segment, Method method, const JudgeTolerance& tol);

/// The peer's answer as a Summary (touches shorter than tau dropped).
Summary summarize(const PeerAnswer& answer, const Segment& segment, double tau);
/// A method's answer as a Summary.
Summary summarize(const SegmentHit& hit, const Segment& segment, double tau);

/// Judges `hit` (from `method`) against the peer's answer `base` for `segment`; re-traces
/// perturbed segments with the peer only when they disagree.
PeerComparison judge(const EmbreePeer& peer, const PeerAnswer& base, const SegmentHit& hit, const Segment& segment,
                     Method method, const JudgeTolerance& tol = {});

}  // namespace tpps::peer
