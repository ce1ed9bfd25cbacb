#include "renderer/accuracy/compare.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "renderer/oracle/exact.h"

namespace tpps {

namespace {
double max_abs(const glm::dvec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }
}  // namespace

double ambiguity_epsilon(const Polytope& polytope, const Segment& segment, const Tolerance& tol) {
  const double s = std::max({polytope.scale, max_abs(segment.p), max_abs(segment.q)});
  return tol.ambiguous_ulps * std::ldexp(1.0, -23) * s;
}

ReferenceFn exact_reference(const std::vector<Solid>& solids) {
  return [solids](const std::vector<Segment>& segments) {
    std::vector<SegmentHit> best(segments.size());
    for (std::size_t k = 0; k < solids.size(); ++k) {
      const std::vector<SegmentHit> hits = exact_intersect(solids[k], segments);
      for (std::size_t i = 0; i < segments.size(); ++i)
        if (hits[i].hit && (!best[i].hit || hits[i].t_in < best[i].t_in)) {
          best[i] = hits[i];
          best[i].solid = static_cast<int>(k);
        }
    }
    return best;
  };
}

namespace {
constexpr int kTilts = 64;  // crossing points of the tilted perturbations: t = k / kTilts

// The ends moved to opposite sides, P by a·d and Q by −b·d with a, b ≤ 1, so a segment that
// lay in a plane crosses it at c = a / (a + b).
Segment tilted(const Segment& s, const glm::dvec3& d, double c) {
  return {s.p + d * std::min(1.0, c / (1.0 - c)), s.q - d * std::min(1.0, (1.0 - c) / c)};
}
}  // namespace

std::vector<Segment> perturbed_segments(const Segment& segment, double epsilon, const std::vector<double>& crossings) {
  std::vector<glm::dvec3> axes;
  for (int a = 0; a < 3; ++a)
    for (double sign : {1.0, -1.0}) {
      glm::dvec3 d(0.0);
      d[a] = sign * epsilon;
      axes.push_back(d);
    }
  const double e = epsilon / std::sqrt(3.0);
  for (int i = 0; i < 8; ++i) axes.emplace_back(i & 1 ? e : -e, i & 2 ? e : -e, i & 4 ? e : -e);
  std::vector<Segment> out;
  for (std::size_t k = 0; k < axes.size(); ++k) {
    const glm::dvec3& d = axes[k];
    out.push_back({segment.p + d, segment.q + d});  // shifted
    if (k >= 6) continue;
    out.push_back({segment.p + d, segment.q});  // one end moved
    out.push_back({segment.p, segment.q + d});
    // Tilted to cross a plane the segment lay in at c = 1/64 … 63/64.
    for (int k = 1; k < kTilts; ++k) out.push_back(tilted(segment, d, double(k) / kTilts));
  }
  for (double c : crossings)  // after the 404, in the same order of axes
    for (std::size_t k = 0; k < 6 && c > 0.0 && c < 1.0; ++k) out.push_back(tilted(segment, axes[k], c));
  return out;
}

namespace {
// A hit whose chord is a touch counts as a miss.
bool real_hit(const SegmentHit& h, const Segment& segment, double diameter, const Tolerance& tol) {
  return h.hit && (h.t_out - h.t_in) * glm::length(segment.q - segment.p) > tol.depth_relative * diameter;
}
}  // namespace

Comparison compare_hit(const SegmentHit& m, const SegmentHit& ref, const Segment& segment,
                       const std::vector<Polytope>& polytopes, const Tolerance& tol, const ReferenceFn& reference_at) {
  Comparison c;
  auto diameter_of = [&](int solid) {
    if (polytopes.empty()) return 0.0;
    return polytopes[std::clamp(solid, 0, static_cast<int>(polytopes.size()) - 1)].diameter;
  };
  const double length = glm::length(segment.q - segment.p);
  c.non_finite = m.hit && !(std::isfinite(m.t_in) && std::isfinite(m.t_out));
  const bool m_hit = c.non_finite || real_hit(m, segment, diameter_of(m.solid), tol);
  const bool ref_hit = real_hit(ref, segment, diameter_of(ref.solid), tol);
  c.both_hit = m_hit && ref_hit;
  c.hole = ref_hit && !m_hit;
  c.spurious = m_hit && !ref_hit;
  if (c.both_hit && !c.non_finite) {
    c.t_error = std::max(std::abs(m.t_in - ref.t_in), std::abs(m.t_out - ref.t_out));
    c.depth_off = c.t_error * length > tol.depth_relative * diameter_of(ref.solid);
  }
  const bool solid_mixup = c.both_hit && polytopes.size() > 1 && m.solid != ref.solid;
  const bool mismatch = c.hole || c.spurious || c.depth_off || c.non_finite || solid_mixup;
  if (!mismatch) return c;
  for (const Polytope& p : polytopes) c.epsilon = std::max(c.epsilon, ambiguity_epsilon(p, segment, tol));
  c.verdict = Verdict::Wrong;
  if (c.non_finite || !reference_at) return c;
  // Tilted also to cross at the method's own entry and exit: a segment in a face plane can
  // leave (enter) that plane's half-space anywhere along it, also between the 1/64 grid — next
  // to the other crossing, where the grid's nearest tilt may already miss.
  const std::vector<Segment> nearby =
      perturbed_segments(segment, c.epsilon, m_hit ? std::vector<double>{m.t_in, m.t_out} : std::vector<double>{});
  const std::vector<SegmentHit> answers = reference_at(nearby);
  double in_lo = INFINITY, in_hi = -INFINITY, out_lo = INFINITY, out_hi = -INFINITY;
  bool status_agrees = false;
  for (std::size_t i = 0; i < answers.size(); ++i) {
    const SegmentHit& a = answers[i];
    const bool a_hit = real_hit(a, nearby[i], diameter_of(a.solid), tol);
    if (a_hit != m_hit) continue;
    if (!m_hit) {
      status_agrees = true;
      continue;
    }
    if (polytopes.size() > 1 && a.solid != m.solid) continue;
    status_agrees = true;
    in_lo = std::min(in_lo, a.t_in), in_hi = std::max(in_hi, a.t_in);
    out_lo = std::min(out_lo, a.t_out), out_hi = std::max(out_hi, a.t_out);
  }
  bool ambiguous = status_agrees;
  if (ambiguous && m_hit) {
    const double slack = length > 0.0 ? tol.depth_relative * diameter_of(m.solid) / length : 0.0;
    ambiguous = m.t_in >= in_lo - slack && m.t_in <= in_hi + slack && m.t_out >= out_lo - slack &&
                m.t_out <= out_hi + slack;
  }
  if (ambiguous) c.verdict = Verdict::Ambiguous;
  return c;
}

}  // namespace tpps

namespace tpps {

void Tally::add(const Comparison& c) {
  ++segments;
  if (c.non_finite) ++non_finite;
  if (c.both_hit && !c.non_finite) {
    ++both_hit;
    max_t_error = std::max(max_t_error, c.t_error);
  }
  if (c.verdict == Verdict::Agree) ++agree;
  if (c.verdict == Verdict::Ambiguous) ++ambiguous;
  if (c.verdict != Verdict::Wrong) return;
  ++wrong;
  if (c.hole) ++wrong_holes;
  else if (c.spurious) ++wrong_spurious;
  else ++wrong_depth;
}

}  // namespace tpps
