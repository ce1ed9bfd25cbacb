#include "renderer/geometry/solid_enclosure.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <queue>

#include "renderer/expr/expr.h"

namespace tpps {

using expr::Interval;

namespace {
Interval mul(Interval a, Interval b) { return expr::apply_interval(expr::Op::Mul, a, b); }
Interval add(Interval a, Interval b) { return expr::apply_interval(expr::Op::Add, a, b); }
Interval sub(Interval a, Interval b) { return expr::apply_interval(expr::Op::Sub, a, b); }

bool uses_sign(const expr::Node& n) {
  if (n.op == expr::Op::Call && n.func == expr::Func::Sign) return true;
  return std::any_of(n.args.begin(), n.args.end(), [](const expr::NodePtr& a) { return uses_sign(*a); });
}

// The range to split: the one along which g can change most (width × |∂g/∂k|), so ranges g
// does not depend on are never split; the widest where the derivatives say nothing.
int split_axis(const SolidEnclosure& e, const LinearForm* forms, int count, const ParamBox& b,
               const SolidEnclosure::Values& v) {
  int axis = -1;
  double best = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double w = b.range[k].width();
    if (!(w > 1e-12)) continue;
    double change = 0.0;
    for (int i = 0; i < count; ++i) change = std::max(change, w * e.derivative(forms[i], k, v).magnitude());
    if (!std::isfinite(change)) change = 1e300 * w;
    if (axis < 0 || change > best) best = change, axis = k;
  }
  return axis;
}

std::array<ParamBox, 2> split(const ParamBox& b, int axis) {
  std::array<ParamBox, 2> out{b, b};
  const double m = b.range[axis].mid();
  out[0].range[axis].hi = m;
  out[1].range[axis].lo = m;
  return out;
}
}  // namespace

ParamBox ParamBox::cube() { return {{{0.0, 1.0}, {0.0, 1.0}, {0.0, 1.0}}}; }

ParamBox ParamBox::face(int face) {
  ParamBox b = cube();
  b.range[face / 2] = Interval::point(face & 1);
  return b;
}

glm::dvec3 ParamBox::centre() const { return {range[0].mid(), range[1].mid(), range[2].mid()}; }

SolidEnclosure::SolidEnclosure(const Solid& solid) {
  for (const expr::NodePtr& f : solid.weights) {
    weight_slots_.push_back(tape_.add(f));
    centre_slots_.push_back(centre_tape_.add(f));
    mean_value_ok_ = mean_value_ok_ && !uses_sign(*f);
  }
  for (const expr::NodePtr& f : solid.weights) polynomials_.push_back(expr::to_polynomial(f, atoms_));
  for (const expr::NodePtr& f : solid.weights)
    derivative_slots_.push_back({tape_.add(expr::derivative(f, 0)), tape_.add(expr::derivative(f, 1)),
                                 tape_.add(expr::derivative(f, 2))});
}

std::optional<expr::Polynomial> SolidEnclosure::polynomial(const LinearForm& g) const {
  std::vector<std::pair<double, double>> coeff;
  std::vector<expr::Polynomial> ps;
  for (std::size_t i = 0; i < weight_slots_.size(); ++i) {
    const Interval c = g.coeff[i];
    if (c.lo == 0.0 && c.hi == 0.0) continue;
    if (!polynomials_[i]) return std::nullopt;
    coeff.emplace_back(c.mid(), c.hi - c.lo);
    ps.push_back(*polynomials_[i]);
  }
  expr::Polynomial one;
  if (g.constant != 0.0) one.terms[{0, 0, 0}] = 1.0;
  coeff.emplace_back(g.constant, 0.0);
  ps.push_back(one);
  return expr::combine(coeff, ps, atoms_);
}

void SolidEnclosure::evaluate(const ParamBox& box, Values& out) const {
  ++evaluations_;
  out.with_derivatives = false;
  out.defined = centre_tape_.eval_box(box.range, out.weight_regs);
  const glm::dvec3 c = box.centre();
  const Interval at[3] = {Interval::point(c.x), Interval::point(c.y), Interval::point(c.z)};
  out.defined = centre_tape_.eval_box(at, out.centre_regs) && out.defined;
}

void SolidEnclosure::add_derivatives(const ParamBox& box, Values& out) const {
  out.with_derivatives = true;
  out.defined = tape_.eval_box(box.range, out.regs) && out.defined;
}

Interval SolidEnclosure::at_centre(const LinearForm& g, const Values& v) const {
  Interval sum = Interval::point(g.constant);
  for (std::size_t i = 0; i < weight_slots_.size(); ++i)
    if (g.coeff[i].lo != 0.0 || g.coeff[i].hi != 0.0) sum = add(sum, mul(g.coeff[i], v.centre_regs[centre_slots_[i]]));
  return sum;
}

Interval SolidEnclosure::derivative(const LinearForm& g, int var, const Values& v) const {
  if (!v.with_derivatives || !v.defined || !mean_value_ok_) return Interval::entire();
  Interval d = Interval::point(0.0);
  for (std::size_t i = 0; i < weight_slots_.size(); ++i)
    if (g.coeff[i].lo != 0.0 || g.coeff[i].hi != 0.0) d = add(d, mul(g.coeff[i], v.regs[derivative_slots_[i][var]]));
  return d;
}

Interval SolidEnclosure::natural(const LinearForm& g, const Values& v) const {
  Interval sum = Interval::point(g.constant);
  for (std::size_t i = 0; i < weight_slots_.size(); ++i)
    if (g.coeff[i].lo != 0.0 || g.coeff[i].hi != 0.0) sum = add(sum, mul(g.coeff[i], v.weight_regs[centre_slots_[i]]));
  return sum;
}

Interval SolidEnclosure::enclose(const LinearForm& g, const ParamBox& box, const Values& v) const {
  const Interval natural = this->natural(g, v);
  if (!v.with_derivatives || !v.defined || !mean_value_ok_) return natural;
  const glm::dvec3 c = box.centre();
  Interval mean = at_centre(g, v);
  for (int k = 0; k < 3; ++k) {
    if (box.range[k].width() == 0.0) continue;
    mean = add(mean, mul(derivative(g, k, v), sub(box.range[k], Interval::point(c[k]))));
  }
  const Interval both = expr::intersect(natural, mean);
  return both.is_empty() ? natural : both;
}

std::array<LinearForm, 3> coordinate_forms(const Solid& solid, const glm::dvec3& origin) {
  std::array<LinearForm, 3> m;
  for (int k = 0; k < 3; ++k) {
    m[k].constant = origin[k];
    for (const glm::dvec3& p : solid.points) m[k].coeff.push_back(sub(Interval::point(p[k]), Interval::point(origin[k])));
  }
  return m;
}

Bounds enclosing_box(const SolidEnclosure& e, const std::array<LinearForm, 3>& m, const ParamBox& region,
                     const Bounds& at_least, int budget, const gl::StopToken& stop) {
  Bounds out = at_least;
  std::deque<ParamBox> todo{region};
  SolidEnclosure::Values v;
  int evaluated = 0;
  while (!todo.empty()) {
    if ((evaluated & 63) == 0) gl::throw_if_stopped(stop);
    const ParamBox box = todo.front();
    todo.pop_front();
    e.evaluate(box, v);
    ++evaluated;
    Interval r[3];
    auto inside = [&] {
      for (int k = 0; k < 3; ++k)
        if (!r[k].is_empty() && (r[k].lo < at_least.lo[k] || r[k].hi > at_least.hi[k])) return false;
      return true;
    };
    for (int k = 0; k < 3; ++k) r[k] = e.natural(m[k], v);
    if (inside()) continue;
    e.add_derivatives(box, v);
    for (int k = 0; k < 3; ++k) r[k] = e.enclose(m[k], box, v);
    if (inside()) continue;
    const int axis = split_axis(e, m.data(), 3, box, v);
    if (axis >= 0 && evaluated + static_cast<int>(todo.size()) + 2 <= budget) {
      for (const ParamBox& half : split(box, axis)) todo.push_back(half);
      continue;
    }
    for (int k = 0; k < 3; ++k)
      if (!r[k].is_empty()) out.lo[k] = std::min(out.lo[k], r[k].lo), out.hi[k] = std::max(out.hi[k], r[k].hi);
  }
  return out;
}

BoundSearch max_at_most(const SolidEnclosure& e, const LinearForm& g, const ParamBox& region, double limit, int budget,
                        const gl::StopToken& stop) {
  struct Item {
    double upper;
    ParamBox box;
    int axis;  // where to split it (split_axis)
    bool operator<(const Item& o) const { return upper < o.upper; }
  };
  BoundSearch out;
  std::priority_queue<Item> heap;
  SolidEnclosure::Values v;
  // Evaluates `box` (shrunk by the monotonicity test): true when its centre proves g > limit
  // (out says where).
  // True when the centre of `box` (weights in v) proves g > limit; records the witness.
  auto centre_fails = [&](const ParamBox& box) {
    const Interval c = e.at_centre(g, v);
    if (c.is_empty() || c.lo <= limit) return false;
    out.verdict = BoundSearch::Verdict::Fails;
    out.witness = box.centre();
    out.value = c.lo;
    return true;
  };
  auto push = [&](ParamBox box) {
    e.evaluate(box, v);
    ++out.boxes;
    {
      if (centre_fails(box)) return true;
      const Interval r = e.natural(g, v);
      if (r.is_empty() || r.hi <= limit) return false;  // settled without derivatives
    }
    bool first = true;
    for (bool shrunk = true; shrunk; first = false) {
      if (!first) {  // the box shrank: its weights again
        e.evaluate(box, v);
        ++out.boxes;
      }
      e.add_derivatives(box, v);
      shrunk = false;
      for (int k = 0; k < 3; ++k) {
        if (box.range[k].width() == 0.0) continue;
        const Interval d = e.derivative(g, k, v);
        if (d.lo >= 0.0) box.range[k] = Interval::point(box.range[k].hi), shrunk = true;
        else if (d.hi <= 0.0) box.range[k] = Interval::point(box.range[k].lo), shrunk = true;
      }
    }
    if (centre_fails(box)) return true;
    const Interval r = e.enclose(g, box, v);
    if (!r.is_empty() && r.hi > limit) heap.push({r.hi, box, split_axis(e, &g, 1, box, v)});
    return false;
  };
  if (push(region)) return out;
  double unsplittable = -INFINITY;  // the largest upper bound of boxes too small to split
  while (!heap.empty()) {
    if ((out.boxes & 63) == 0) gl::throw_if_stopped(stop);
    const Item top = heap.top();
    heap.pop();
    const int axis = top.axis;
    if (axis < 0) {
      unsplittable = std::max(unsplittable, top.upper);
      continue;
    }
    if (out.boxes + 2 > budget) {
      out.value = top.upper;
      return out;  // Undecided
    }
    for (const ParamBox& half : split(top.box, axis))
      if (push(half)) return out;
  }
  if (unsplittable > limit) {
    out.value = unsplittable;
    return out;
  }
  out.verdict = BoundSearch::Verdict::Holds;
  return out;
}

}  // namespace tpps
