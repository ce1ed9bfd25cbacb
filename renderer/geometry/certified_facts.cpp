#include "renderer/geometry/certified_facts.h"

#include <cmath>
#include <cstdio>

#include <glm/common.hpp>

#include "renderer/core/error.h"

namespace tpps {

using expr::Interval;
using Verdict = BoundSearch::Verdict;

namespace {
bool finite(const Bounds& b) {
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(b.lo[k]) || !std::isfinite(b.hi[k])) return false;
  return true;
}

glm::dvec3 centre_of(const Bounds& b) { return 0.5 * (b.lo + b.hi); }

// n·M − offset as a form: Σ (n·P_i − offset)·f_i (Σ f_i = 1), every coefficient rounded outward.
LinearForm plane_form(const Solid& solid, const FacePlane& plane, double sign) {
  LinearForm g;
  for (const glm::dvec3& p : solid.points) {
    Interval d = Interval::point(-plane.offset);
    for (int k = 0; k < 3; ++k)
      d = expr::apply_interval(expr::Op::Add, d,
                               expr::apply_interval(expr::Op::Mul, Interval::point(plane.normal[k]), Interval::point(p[k])));
    g.coeff.push_back(sign > 0 ? d : expr::negate(d));
  }
  return g;
}

std::string where(const BoundSearch& s) {
  char buf[160];
  if (s.verdict == Verdict::Fails)
    std::snprintf(buf, sizeof buf, "%.6g at (u,v,w) = (%.6g, %.6g, %.6g)", s.value, s.witness.x, s.witness.y, s.witness.z);
  else
    std::snprintf(buf, sizeof buf, "%.3g", s.value);
  return buf;
}

// Both sides of |g| ≤ tol: fails when either fails, holds when both hold.
Certificate both_sides(const SolidEnclosure& e, const LinearForm& g, const LinearForm& minus_g, const ParamBox& region,
                       double tol, int budget, const gl::StopToken& stop) {
  const BoundSearch above = max_at_most(e, g, region, tol, budget, stop);
  if (above.verdict == Verdict::Fails) return {Verdict::Fails, where(above)};
  const BoundSearch below = max_at_most(e, minus_g, region, tol, budget, stop);
  if (below.verdict == Verdict::Fails) {
    BoundSearch flipped = below;
    flipped.value = -below.value;
    return {Verdict::Fails, where(flipped)};
  }
  if (above.verdict == Verdict::Holds && below.verdict == Verdict::Holds) return {Verdict::Holds, ""};
  return {Verdict::Undecided, where(above.verdict == Verdict::Undecided ? above : below)};
}
}  // namespace

Bounds certified_bounds(const Solid& solid, const SolidEnclosure& e, const Bounds& sampled, const gl::StopToken& stop) {
  const Bounds b = enclosing_box(e, coordinate_forms(solid, centre_of(sampled)), ParamBox::cube(), sampled,
                                 kBoundsBudget, stop);
  if (!finite(b))
    throw UserError("", "the solid could not be bounded: interval enclosures of M(u,v,w) over the parameter cube are "
                        "unbounded (a weight has a pole, divides by something that reaches 0, or overflows); "
                        "rewrite the weights so that they stay finite on [0,1]^3");
  return b;
}

std::vector<Bounds> certified_face_bounds(const Solid& solid, const SolidEnclosure& e, std::vector<Bounds> sampled,
                                          const gl::StopToken& stop) {
  Bounds all = sampled.front();
  for (const Bounds& b : sampled) all.lo = glm::min(all.lo, b.lo), all.hi = glm::max(all.hi, b.hi);
  const std::array<LinearForm, 3> m = coordinate_forms(solid, centre_of(all));
  for (int f = 0; f < 6; ++f) {
    sampled[f] = enclosing_box(e, m, ParamBox::face(f), sampled[f], kFaceBoundsBudget, stop);
    if (!finite(sampled[f]))
      throw UserError("", "the solid could not be bounded: interval enclosures of one of its faces are unbounded "
                          "(a weight has a pole or overflows); rewrite the weights so that they stay finite on [0,1]^3");
  }
  return sampled;
}

Certificate certify_on_plane(const Solid& solid, const SolidEnclosure& e, int face, const FacePlane& plane, double tol,
                             const gl::StopToken& stop) {
  // Polynomial weights: the face's distance to the plane, expanded, is provably at most its
  // coefficients' L1 norm (plus their rounding) anywhere on the face.
  if (const std::optional<expr::Polynomial> p = e.polynomial(plane_form(solid, plane, 1.0))) {
    if (e.polynomial_bound(e.on_face(*p, face)) <= tol) return {Verdict::Holds, ""};
  }
  return both_sides(e, plane_form(solid, plane, 1.0), plane_form(solid, plane, -1.0), ParamBox::face(face), tol,
                    kFlatBudget, stop);
}

Certificate certify_inside_plane(const Solid& solid, const SolidEnclosure& e, int face, const FacePlane& plane,
                                 double tol, const gl::StopToken& stop) {
  const LinearForm g = plane_form(solid, plane, 1.0);
  // The expanded form cancels what the weights share (M = (4u(1−u), v, w): the omitted weight
  // holds −4u(1−u) again): its enclosure over the face may already settle it.
  if (const std::optional<expr::Polynomial> p = e.polynomial(g); p && e.polynomial_range(e.on_face(*p, face), face).hi <= tol)
    return {Verdict::Holds, ""};
  const BoundSearch s = max_at_most(e, g, ParamBox::face(face), tol, kInsideBudget, stop);
  return {s.verdict, s.verdict == Verdict::Holds ? "" : where(s)};
}

Certificate certify_weight_sum(const SolidEnclosure& e, double tol, const gl::StopToken& stop) {
  LinearForm g, minus_g;
  g.coeff.assign(e.weight_count(), Interval::point(1.0));
  g.constant = -1.0;
  minus_g.coeff.assign(e.weight_count(), Interval::point(-1.0));
  minus_g.constant = 1.0;
  if (const std::optional<expr::Polynomial> p = e.polynomial(g); p && e.polynomial_bound(*p) <= tol) return {Verdict::Holds, ""};
  return both_sides(e, g, minus_g, ParamBox::cube(), tol, kSumBudget, stop);
}

}  // namespace tpps
