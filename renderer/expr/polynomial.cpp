// Symbolic expansion of weight expressions (polynomial.h). Error bounds: every coefficient
// operation is one rounding (relative error ≤ 2⁻⁵³); a coefficient of a product is a sum of at
// most n products, whose rounding is at most 1.01·n·2⁻⁵³ times the sum of their sizes. The bounds
// are carried in the weighted L1 norm of the coefficients (Polynomial::norm), which is
// submultiplicative because a product's monomial weight is the product of its factors'.
#include "renderer/expr/polynomial.h"

#include <algorithm>
#include <cmath>

#include "renderer/expr/interval.h"
#include "renderer/expr/internal.h"

namespace tpps::expr {

namespace {
constexpr double kUnit = 1.1102230246251565e-16;  // 2^-53
using Monomial = std::vector<int>;

void trim(Monomial& m) {
  while (m.size() > 3 && m.back() == 0) m.pop_back();
}

int degree(const Monomial& m) {
  int d = 0;
  for (int e : m) d += e;
  return d;
}

Polynomial constant(double c) {
  Polynomial p;
  if (c != 0.0) p.terms[Monomial{0, 0, 0}] = c;
  return p;
}

Polynomial single(int index) {  // a variable (0..2) or an atom (3 + i)
  Monomial m(static_cast<std::size_t>(std::max(3, index + 1)), 0);
  m[static_cast<std::size_t>(index)] = 1;
  Polynomial p;
  p.terms[m] = 1.0;
  return p;
}

void drop_zeros(Polynomial& p) {
  for (auto it = p.terms.begin(); it != p.terms.end();) it = it->second == 0.0 ? p.terms.erase(it) : std::next(it);
}

Polynomial add(const Polynomial& a, const Polynomial& b, double sign, const AtomTable& t) {
  Polynomial r = a;
  for (const auto& [m, c] : b.terms) r.terms[m] += sign * c;
  r.error = a.error + b.error + kUnit * (a.norm(t) + b.norm(t));
  drop_zeros(r);
  return r;
}

std::optional<Polynomial> mul(const Polynomial& a, const Polynomial& b, const AtomTable& t) {
  Polynomial r;
  for (const auto& [ma, ca] : a.terms)
    for (const auto& [mb, cb] : b.terms) {
      Monomial m(std::max(ma.size(), mb.size()), 0);
      for (std::size_t i = 0; i < m.size(); ++i) m[i] = (i < ma.size() ? ma[i] : 0) + (i < mb.size() ? mb[i] : 0);
      if (degree(m) > kMaxPolynomialDegree) return std::nullopt;
      r.terms[m] += ca * cb;
    }
  if (r.terms.size() > kMaxPolynomialTerms) return std::nullopt;
  const double n = static_cast<double>(std::max(a.terms.size(), b.terms.size()) + 1);
  const double na = a.norm(t), nb = b.norm(t);
  r.error = a.error * (nb + b.error) + b.error * na + 1.01 * n * kUnit * na * nb;
  drop_zeros(r);
  return r;
}

bool is_number(const Polynomial& p) {
  return p.error == 0.0 && (p.terms.empty() || (p.terms.size() == 1 && degree(p.terms.begin()->first) == 0));
}
double number_of(const Polynomial& p) { return p.terms.empty() ? 0.0 : p.terms.begin()->second; }

std::optional<Polynomial> power(const Polynomial& base, double exponent, const AtomTable& t) {
  if (!(exponent >= 0.0) || exponent != std::trunc(exponent) || exponent > kMaxPolynomialDegree) return std::nullopt;
  std::optional<Polynomial> r = constant(1.0);
  for (int i = 0; i < static_cast<int>(exponent) && r; ++i) r = mul(*r, base, t);
  return r;
}

std::optional<Polynomial> expand(const NodePtr& node, AtomTable& t);

// `node` as an atom: one more variable.
std::optional<Polynomial> atom(const NodePtr& node, AtomTable& t) {
  const int i = t.index_of(node);
  if (i < 0) return std::nullopt;
  return single(3 + i);
}

std::optional<Polynomial> expand(const NodePtr& node, AtomTable& t) {
  const Node& n = *node;
  detail::check_node(n);
  switch (n.op) {
    case Op::Number: return constant(n.value);
    case Op::Var: return single(n.var);
    case Op::Neg: {
      std::optional<Polynomial> a = expand(n.args[0], t);
      if (a)
        for (auto& [m, c] : a->terms) c = -c;
      return a;
    }
    case Op::Add:
    case Op::Sub:
    case Op::Mul: {
      std::optional<Polynomial> a = expand(n.args[0], t), b = expand(n.args[1], t);
      if (!a || !b) return std::nullopt;
      if (n.op == Op::Mul) return mul(*a, *b, t);
      return add(*a, *b, n.op == Op::Add ? 1.0 : -1.0, t);
    }
    case Op::Div: {
      std::optional<Polynomial> b = expand(n.args[1], t);
      if (!b) return std::nullopt;
      const double d = number_of(*b);
      if (!is_number(*b) || d == 0.0 || !std::isfinite(d)) return atom(node, t);
      std::optional<Polynomial> a = expand(n.args[0], t);
      if (!a) return std::nullopt;
      for (auto& [m, c] : a->terms) c /= d;
      a->error = a->error / std::abs(d) + kUnit * a->norm(t);
      return a;
    }
    case Op::Pow:
    case Op::Call: {
      if (n.op == Op::Call && n.func != Func::Pow) return atom(node, t);
      std::optional<Polynomial> b = expand(n.args[1], t);
      if (!b) return std::nullopt;
      const double e = number_of(*b);
      if (!is_number(*b) || !(e >= 0.0) || e != std::trunc(e) || e > kMaxPolynomialDegree) return atom(node, t);
      std::optional<Polynomial> a = expand(n.args[0], t);
      if (!a) return std::nullopt;
      return power(*a, e, t);
    }
  }
  return std::nullopt;
}
}  // namespace

int AtomTable::index_of(const NodePtr& node) {
  for (std::size_t i = 0; i < atoms_.size(); ++i)
    if (atoms_[i] == node || equal(*atoms_[i], *node)) return weights_[i] > 0.0 ? static_cast<int>(i) : -1;
  const Interval cube[3] = {{0.0, 1.0}, {0.0, 1.0}, {0.0, 1.0}};
  const double size = eval_interval(*node, cube).magnitude();
  atoms_.push_back(node);
  weights_.push_back(std::isfinite(size) ? std::nextafter(std::max(1.0, size), INFINITY) : -1.0);
  return weights_.back() > 0.0 ? static_cast<int>(atoms_.size()) - 1 : -1;
}

double Polynomial::norm(const AtomTable& atoms) const {
  double s = 0.0;
  for (const auto& [m, c] : terms) {
    double w = std::abs(c);
    for (std::size_t i = 3; i < m.size(); ++i)
      for (int e = 0; e < m[i]; ++e) w *= atoms.weight(static_cast<int>(i) - 3);
    s += w;
  }
  return s * (1.0 + 4.0 * kUnit * static_cast<double>(terms.size() + kMaxPolynomialDegree));  // rounded up
}

std::optional<Polynomial> to_polynomial(const NodePtr& node, AtomTable& atoms) {
  if (!node) return std::nullopt;
  std::optional<Polynomial> p = expand(node, atoms);
  if (p && (p->terms.size() > kMaxPolynomialTerms || !std::isfinite(p->error) || !std::isfinite(p->norm(atoms))))
    return std::nullopt;
  return p;
}

Polynomial combine(const std::vector<std::pair<double, double>>& coeff_and_radius, const std::vector<Polynomial>& ps,
                   const AtomTable& atoms) {
  Polynomial r;
  double bound = 0.0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const auto [c, radius] = coeff_and_radius[i];
    if (c == 0.0 && radius == 0.0) continue;
    for (const auto& [m, x] : ps[i].terms) r.terms[m] += c * x;
    const double norm = ps[i].norm(atoms);
    r.error += std::abs(c) * ps[i].error + radius * (norm + ps[i].error);
    bound += std::abs(c) * norm;
  }
  r.error += 1.01 * static_cast<double>(2 * ps.size() + 1) * kUnit * bound;
  drop_zeros(r);
  return r;
}

Interval enclose(const Polynomial& p, const Interval (&box)[3], const AtomTable& atoms) {
  std::vector<Interval> atom_range;
  Interval sum = Interval::point(0.0);
  for (const auto& [m, c] : p.terms) {
    Interval term = Interval::point(c);
    for (std::size_t i = 0; i < m.size(); ++i) {
      if (m[i] == 0) continue;
      if (i >= 3) {
        while (atom_range.size() <= i - 3) atom_range.push_back(atoms.range(static_cast<int>(atom_range.size()), box));
      }
      const Interval base = i < 3 ? box[i] : atom_range[i - 3];
      term = apply_interval(Op::Mul, term, apply_interval(Op::Pow, base, Interval::point(m[i])));
    }
    sum = apply_interval(Op::Add, sum, term);
  }
  return apply_interval(Op::Add, sum, {-p.error, p.error});
}

Polynomial restrict_to(const Polynomial& p, int var, int value, const AtomTable& atoms) {
  Polynomial r;
  for (const auto& [m, c] : p.terms) {
    if (value == 0 && m[static_cast<std::size_t>(var)] != 0) continue;
    Monomial k = m;
    k[static_cast<std::size_t>(var)] = 0;
    trim(k);
    r.terms[k] += c;
  }
  r.error = p.error + 1.01 * static_cast<double>(p.terms.size() + 1) * kUnit * p.norm(atoms);
  drop_zeros(r);
  return r;
}

}  // namespace tpps::expr
