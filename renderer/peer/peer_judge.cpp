#include "renderer/peer/peer_judge.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace tpps::peer {

namespace {

constexpr double kUlp = 1.0 / (1 << 23);  // 2⁻²³: float32 ulp at magnitude 1

double max_abs(const glm::dvec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }

// Origin of the method's float32 coordinates, and the size of the solid from it.
void frame_of(const EmbreePeer& peer, Method method, glm::dvec3& origin, double& solid_size) {
  const PeerMesh& m = peer.mesh();
  origin = method == Method::NewtonFd ? glm::dvec3(0.0) : 0.5 * (m.lo + m.hi);
  solid_size = std::max(max_abs(m.lo - origin), max_abs(m.hi - origin));
}

bool same(const Summary& a, const Summary& b, double tau_t) {
  if (a.hit != b.hit) return false;
  return !a.hit || (std::abs(a.t_in - b.t_in) <= tau_t && std::abs(a.t_out - b.t_out) <= tau_t);
}

}  // namespace

double depth_tolerance(const EmbreePeer& peer, const Segment& s, Method method, const JudgeTolerance& tol) {
  glm::dvec3 o;
  double size;
  frame_of(peer, method, o, size);
  return tol.depth_ulps * kUlp * std::max({size, max_abs(s.p - o), max_abs(s.q - o)});
}

Summary summarize(const PeerAnswer& a, const Segment& s, double tau) {
  const double len = glm::length(s.q - s.p);
  Summary out;
  for (const auto& [t0, t1] : a.intervals) {
    if ((t1 - t0) * len < tau) continue;
    if (!out.hit) out.t_in = t0;
    out.hit = true;
    out.t_out = t1;
    ++out.intervals;
  }
  return out;
}

Summary summarize(const SegmentHit& h, const Segment& s, double tau) {
  PeerAnswer a;
  if (h.hit) a.intervals = h.intervals.empty() ? std::vector<std::pair<double, double>>{{h.t_in, h.t_out}} : h.intervals;
  return summarize(a, s, tau);
}

PeerComparison judge(const EmbreePeer& peer, const PeerAnswer& base, const SegmentHit& hit, const Segment& s,
                     Method method, const JudgeTolerance& tol) {
  PeerComparison c;
  const double len = glm::length(s.q - s.p);
  c.tau = depth_tolerance(peer, s, method, tol);
  const double tau_t = len > 0 ? c.tau / len : INFINITY;
  c.peer = summarize(base, s, c.tau);
  c.method = summarize(hit, s, c.tau);
  c.non_finite = hit.hit && !(std::isfinite(hit.t_in) && std::isfinite(hit.t_out));
  if (c.non_finite) {
    c.verdict = PeerVerdict::Wrong;
    return c;
  }
  if (c.peer.hit && c.method.hit)
    c.error = std::max(std::abs(c.peer.t_in - c.method.t_in), std::abs(c.peer.t_out - c.method.t_out)) * len;
  // A parity defect (a lone crossing within float32 reach of a vertex or edge): the peer
  // cannot decide this segment, so only the perturbed answers count.
  const bool undecided = base.defects > 0;
  // The touch threshold is a cut through a continuum: compare the chords with touches kept
  // too, when both answers have as many of them (two touches at a and b are no chord [a, b]).
  const Summary peer_all = summarize(base, s, 0.0), method_all = summarize(hit, s, 0.0);
  const bool agrees_base = same(c.peer, c.method, tau_t) ||
                           (peer_all.intervals == method_all.intervals && same(peer_all, method_all, tau_t));
  if (!undecided && agrees_base) return c;
  c.hole = c.peer.hit && !c.method.hit;
  c.spurious = !c.peer.hit && c.method.hit;
  c.depth_off = c.peer.hit && c.method.hit;

  // The band: perturb P and Q by ε and re-trace with the peer.
  glm::dvec3 o;
  double size;
  frame_of(peer, method, o, size);
  const double floor_eps = 2.0 * peer.mesh().chord_tolerance;
  const double ep = std::max(tol.perturb_ulps * kUlp * std::max(size, max_abs(s.p - o)), floor_eps);
  const double eq = std::max(tol.perturb_ulps * kUlp * std::max(size, max_abs(s.q - o)), floor_eps);
  const glm::dvec3 d = len > 0 ? (s.q - s.p) / len : glm::dvec3(1, 0, 0);
  const glm::dvec3 helper = std::abs(d.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 n1 = glm::normalize(glm::cross(d, helper)), n2 = glm::cross(d, n1);
  const glm::dvec3 dp[8] = {n1, -n1, n2, -n2, n1, n2, d, -d};
  const double qs[8] = {1, 1, 1, 1, -1, -1, 1, 1};  // Q moves with P, or against it (tilt)
  const bool base_counts = !undecided;
  bool changed = undecided, envelope_hit = base_counts && c.peer.hit, envelope_miss = base_counts && !c.peer.hit;
  double in_lo = envelope_hit ? c.peer.t_in : INFINITY, in_hi = envelope_hit ? c.peer.t_in : -INFINITY;
  double out_lo = envelope_hit ? c.peer.t_out : INFINITY, out_hi = envelope_hit ? c.peer.t_out : -INFINITY;
  for (int k = 0; k < 8; ++k) {
    const Segment ps{s.p + ep * dp[k], s.q + qs[k] * eq * dp[k]};
    const PeerAnswer a = peer.trace(ps);
    const Summary v = summarize(a, ps, c.tau);
    if (a.defects > 0) {  // undecided too: no answer to add
      changed = true;
      continue;
    }
    if (!same(v, c.peer, tau_t)) changed = true;
    if (!v.hit) {
      envelope_miss = true;
      continue;
    }
    envelope_hit = true;
    in_lo = std::min(in_lo, v.t_in), in_hi = std::max(in_hi, v.t_in);
    out_lo = std::min(out_lo, v.t_out), out_hi = std::max(out_hi, v.t_out);
  }
  bool explained = false;
  if (!c.method.hit)
    explained = envelope_miss;
  else
    explained = envelope_hit && c.method.t_in >= in_lo - tau_t && c.method.t_in <= in_hi + tau_t &&
                c.method.t_out >= out_lo - tau_t && c.method.t_out <= out_hi + tau_t;
  if (undecided && explained && agrees_base) {
    c.hole = c.spurious = c.depth_off = false;  // the base was undecided; the perturbed ones confirm it
    return c;
  }
  c.verdict = changed && explained ? PeerVerdict::Ambiguous : PeerVerdict::Wrong;
  return c;
}

}  // namespace tpps::peer
