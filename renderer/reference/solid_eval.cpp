// SolidEval and the solid's scale (curvilinear reference internals).
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "renderer/reference/reference_detail.h"
#include "renderer/geometry/solid_facts.h"

namespace tpps::reference::detail {

namespace {
std::vector<double>& scratch() {
  thread_local std::vector<double> regs;
  return regs;
}
}  // namespace

void SolidEval::build(Compiled& c, bool values, const bool (&first)[3], const bool (&second)[3]) {
  const std::size_t n = solid_.weights.size();
  c.value.assign(n, -1);
  c.d.assign(n, {-1, -1, -1});
  for (std::size_t i = 0; i < n; ++i) {
    const expr::NodePtr& w = solid_.weights[i];
    if (values) c.value[i] = c.tape.add(w);
    for (int a = 0; a < 3; ++a) {
      if (!first[a] && !second[a]) continue;
      const expr::NodePtr d1 = expr::derivative(w, a);
      c.d[i][a] = first[a] ? c.tape.add(d1) : c.tape.add(expr::derivative(d1, a));
    }
  }
}

SolidEval::SolidEval(const Solid& solid) : solid_(solid) {
  const bool none[3] = {false, false, false};
  build(point_, true, none, none);
  const bool masks[4][3] = {{false, true, true}, {true, false, true}, {true, true, false}, {true, true, true}};
  for (int k = 0; k < 4; ++k) build(jacobian_[k], true, masks[k], none);
  for (int a = 0; a < 3; ++a) {
    bool sec[3] = {false, false, false};
    sec[a] = true;
    build(second_[a], false, none, sec);
  }
}

glm::dvec3 SolidEval::sum(const std::vector<double>& regs, const std::vector<int>& slots) const {
  glm::dvec3 m(0.0);
  for (std::size_t i = 0; i < solid_.points.size(); ++i) m += solid_.points[i] * regs[slots[i]];
  return m;
}

glm::dvec3 SolidEval::point(const glm::dvec3& uvw) const {
  std::vector<double>& regs = scratch();
  point_.tape.run(uvw.x, uvw.y, uvw.z, regs);
  return sum(regs, point_.value);
}

glm::dvec3 SolidEval::point_jacobian(const glm::dvec3& uvw, glm::dvec3 (&d)[3], const bool (&need)[3]) const {
  const int k = need[0] && need[1] && need[2] ? 3 : !need[0] ? 0 : !need[1] ? 1 : !need[2] ? 2 : 3;
  const Compiled& c = jacobian_[k];
  std::vector<double>& regs = scratch();
  c.tape.run(uvw.x, uvw.y, uvw.z, regs);
  glm::dvec3 m(0.0);
  d[0] = d[1] = d[2] = glm::dvec3(0.0);
  for (std::size_t i = 0; i < solid_.points.size(); ++i) {
    const glm::dvec3& p = solid_.points[i];
    m += p * regs[c.value[i]];
    for (int a = 0; a < 3; ++a)
      if (c.d[i][a] >= 0) d[a] += p * regs[c.d[i][a]];
  }
  return m;
}

glm::dvec3 SolidEval::second(const glm::dvec3& uvw, int a) const {
  const Compiled& c = second_[a];
  std::vector<double>& regs = scratch();
  c.tape.run(uvw.x, uvw.y, uvw.z, regs);
  glm::dvec3 m(0.0);
  for (std::size_t i = 0; i < solid_.points.size(); ++i) m += solid_.points[i] * regs[c.d[i][a]];
  return m;
}

double solid_scale(const Solid& solid) {
  const Bounds b = solid_facts(solid, false).bounds;
  double s = glm::length(b.hi - b.lo);
  for (const glm::dvec3& p : solid.points) s = std::max({s, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  return s > 0.0 && std::isfinite(s) ? s : 1.0;
}

}  // namespace tpps::reference::detail
