#include "renderer/accuracy/compare.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace tpps {

namespace {
double max_abs(const glm::dvec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }
}  // namespace

double ambiguity_epsilon(const Polytope& polytope, const Segment& segment, const Tolerance& tol) {
  const double s = std::max({polytope.scale, max_abs(segment.p), max_abs(segment.q)});
  return tol.ambiguous_ulps * std::ldexp(1.0, -23) * s;
}

bool near_boundary(const Polytope& polytope, const Segment& segment, double epsilon) {
  return distance_to_edges(polytope, segment) <= epsilon || distance_to_surface(polytope, segment.p) <= epsilon ||
         distance_to_surface(polytope, segment.q) <= epsilon;
}

Comparison compare_hit(const SegmentHit& m, const SegmentHit& ref, const Segment& segment,
                       const std::vector<Polytope>& polytopes, const Tolerance& tol) {
  Comparison c;
  c.non_finite = m.hit && !(std::isfinite(m.t_in) && std::isfinite(m.t_out));
  c.both_hit = m.hit && ref.hit;
  c.hole = ref.hit && !m.hit;
  c.spurious = m.hit && !ref.hit;
  if (c.both_hit && !c.non_finite) {
    c.t_error = std::max(std::abs(m.t_in - ref.t_in), std::abs(m.t_out - ref.t_out));
    double diameter = 0.0;
    const int solid = std::clamp(ref.solid, 0, static_cast<int>(polytopes.size()) - 1);
    if (!polytopes.empty()) diameter = polytopes[solid].diameter;
    c.depth_off = c.t_error * glm::length(segment.q - segment.p) > tol.depth_relative * diameter;
  }
  const bool mismatch = c.hole || c.spurious || c.depth_off || c.non_finite || (m.hit && ref.hit && m.solid != ref.solid);
  if (!mismatch) return c;
  bool ambiguous = false;
  for (const Polytope& p : polytopes) {
    const double eps = ambiguity_epsilon(p, segment, tol);
    c.epsilon = std::max(c.epsilon, eps);
    ambiguous = ambiguous || near_boundary(p, segment, eps);
  }
  c.verdict = ambiguous ? Verdict::Ambiguous : Verdict::Wrong;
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
