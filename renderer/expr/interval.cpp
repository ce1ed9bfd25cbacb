// Interval arithmetic with outward rounding (interval.h).
#include "renderer/expr/interval.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "renderer/expr/internal.h"

namespace tpps::expr {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.141592653589793;
// Below this magnitude the error terms of fma may themselves be rounded (subnormal range): the
// result is then widened both ways without asking whether it was exact.
constexpr double kTiny = 1e-290;

double down(double x) { return std::nextafter(x, -kInf); }
double up(double x) { return std::nextafter(x, kInf); }

// Endpoints of a correctly rounded operation: `r` is the rounded result and `err` the sign of
// (r − exact) — positive when r is above the exact value. Only an inexact side moves.
double lower_of(double r, double err) { return err > 0.0 || std::isnan(err) ? down(r) : r; }
double upper_of(double r, double err) { return err < 0.0 || std::isnan(err) ? up(r) : r; }

double add_lo(double a, double b) {
  const double s = a + b;
  if (!std::isfinite(s)) return std::isinf(a) || std::isinf(b) ? s : (s > 0 ? std::numeric_limits<double>::max() : s);
  const double bb = s - a, err = (a - (s - bb)) + (b - bb);  // exact: a + b = s + err (TwoSum)
  return std::abs(s) < kTiny ? down(s) : lower_of(s, -err);
}
double add_hi(double a, double b) {
  const double s = a + b;
  if (!std::isfinite(s)) return std::isinf(a) || std::isinf(b) ? s : (s < 0 ? -std::numeric_limits<double>::max() : s);
  const double bb = s - a, err = (a - (s - bb)) + (b - bb);
  return std::abs(s) < kTiny ? up(s) : upper_of(s, -err);
}

// One product endpoint: p = a·b rounded, with fma telling whether and which way it rounded.
double mul_lo(double a, double b) {
  if (a == 0.0 || b == 0.0) return 0.0;
  const double p = a * b;
  if (std::isinf(p)) return std::isinf(a) || std::isinf(b) ? p : (p > 0 ? std::numeric_limits<double>::max() : p);
  return std::abs(p) < kTiny ? down(p) : lower_of(p, -std::fma(a, b, -p));
}
double mul_hi(double a, double b) {
  if (a == 0.0 || b == 0.0) return 0.0;
  const double p = a * b;
  if (std::isinf(p)) return std::isinf(a) || std::isinf(b) ? p : (p < 0 ? -std::numeric_limits<double>::max() : p);
  return std::abs(p) < kTiny ? up(p) : upper_of(p, -std::fma(a, b, -p));
}

// a / b for b ≠ 0: r·b − a has the sign of (r − a/b)·b.
double div_lo(double a, double b) {
  const double r = a / b;
  if (!std::isfinite(r) || std::isinf(a) || std::isinf(b)) return std::isinf(r) && std::isfinite(a) && r > 0 ? std::numeric_limits<double>::max() : r;
  if (std::abs(r) < kTiny) return down(r);
  const double e = std::fma(r, b, -a);
  return lower_of(r, b > 0 ? e : -e);
}
double div_hi(double a, double b) {
  const double r = a / b;
  if (!std::isfinite(r) || std::isinf(a) || std::isinf(b)) return std::isinf(r) && std::isfinite(a) && r < 0 ? -std::numeric_limits<double>::max() : r;
  if (std::abs(r) < kTiny) return up(r);
  const double e = std::fma(r, b, -a);
  return upper_of(r, b > 0 ? e : -e);
}

Interval libm(double lo, double hi) { return widen({lo, hi}, 2); }

Interval add(Interval a, Interval b) { return {add_lo(a.lo, b.lo), add_hi(a.hi, b.hi)}; }

Interval mul(Interval a, Interval b) {
  // 0 · ±inf has no value: the product of an unbounded factor with one holding 0 is unbounded.
  if ((std::isinf(a.lo) || std::isinf(a.hi)) && b.contains(0.0)) return Interval::entire();
  if ((std::isinf(b.lo) || std::isinf(b.hi)) && a.contains(0.0)) return Interval::entire();
  const double lo = std::min({mul_lo(a.lo, b.lo), mul_lo(a.lo, b.hi), mul_lo(a.hi, b.lo), mul_lo(a.hi, b.hi)});
  const double hi = std::max({mul_hi(a.lo, b.lo), mul_hi(a.lo, b.hi), mul_hi(a.hi, b.lo), mul_hi(a.hi, b.hi)});
  return {lo, hi};
}

Interval div(Interval a, Interval b) {
  if (b.lo == 0.0 && b.hi == 0.0) return Interval::empty();  // x / 0 is no finite value
  if (b.contains(0.0)) return Interval::entire();
  const double lo = std::min({div_lo(a.lo, b.lo), div_lo(a.lo, b.hi), div_lo(a.hi, b.lo), div_lo(a.hi, b.hi)});
  const double hi = std::max({div_hi(a.lo, b.lo), div_hi(a.lo, b.hi), div_hi(a.hi, b.lo), div_hi(a.hi, b.hi)});
  return {lo, hi};
}

Interval sqrt_of(Interval a) {
  a.lo = std::max(a.lo, 0.0);
  if (a.is_empty()) return Interval::empty();
  auto root = [](double x, bool lower) {
    const double r = std::sqrt(x);
    if (r == 0.0 || std::isinf(r)) return r;
    const double e = std::fma(r, r, -x);  // sign of (r − √x)
    return lower ? (r < kTiny ? down(r) : lower_of(r, e)) : (r < kTiny ? up(r) : upper_of(r, e));
  };
  return {root(a.lo, true), root(a.hi, false)};
}

// Whether [lo, hi] may hold a point offset + k·period for an integer k (with slack for the
// rounding of the division, so "may" errs toward yes).
bool may_hold(double lo, double hi, double offset, double period) {
  const double tl = (lo - offset) / period, th = (hi - offset) / period;
  const double slack = 1e-9 + 1e-13 * std::max(std::abs(tl), std::abs(th));
  return std::floor(th + slack) >= std::ceil(tl - slack);
}

Interval clamp_unit(Interval r) { return {std::max(r.lo, -1.0), std::min(r.hi, 1.0)}; }

Interval sin_of(Interval a) {
  if (!(a.width() < 2 * kPi) || std::max(std::abs(a.lo), std::abs(a.hi)) > 1e12) return {-1.0, 1.0};
  const double s0 = std::sin(a.lo), s1 = std::sin(a.hi);
  Interval r = libm(std::min(s0, s1), std::max(s0, s1));
  if (may_hold(a.lo, a.hi, kPi / 2, 2 * kPi)) r.hi = 1.0;
  if (may_hold(a.lo, a.hi, -kPi / 2, 2 * kPi)) r.lo = -1.0;
  return clamp_unit(r);
}

Interval cos_of(Interval a) {
  if (!(a.width() < 2 * kPi) || std::max(std::abs(a.lo), std::abs(a.hi)) > 1e12) return {-1.0, 1.0};
  const double c0 = std::cos(a.lo), c1 = std::cos(a.hi);
  Interval r = libm(std::min(c0, c1), std::max(c0, c1));
  if (may_hold(a.lo, a.hi, 0.0, 2 * kPi)) r.hi = 1.0;
  if (may_hold(a.lo, a.hi, kPi, 2 * kPi)) r.lo = -1.0;
  return clamp_unit(r);
}

Interval tan_of(Interval a) {
  if (!(a.width() < kPi) || std::max(std::abs(a.lo), std::abs(a.hi)) > 1e12 || may_hold(a.lo, a.hi, kPi / 2, kPi))
    return Interval::entire();
  return libm(std::tan(a.lo), std::tan(a.hi));
}

// A function increasing on its domain [dlo, dhi], applied to a ∩ domain.
template <class F>
Interval increasing(Interval a, double dlo, double dhi, F f) {
  a = intersect(a, {dlo, dhi});
  if (a.is_empty()) return Interval::empty();
  return libm(f(a.lo), f(a.hi));
}

// x^n for an integer n ≥ 1 (std::pow with an integer exponent is within 1 ulp).
Interval integer_power(Interval a, double n) {
  const bool even = std::fmod(n, 2.0) == 0.0;
  if (!even) return libm(std::pow(a.lo, n), std::pow(a.hi, n));
  const double mig = a.contains(0.0) ? 0.0 : std::min(std::abs(a.lo), std::abs(a.hi));
  const double mag = a.magnitude();
  Interval r = libm(std::pow(mig, n), std::pow(mag, n));
  r.lo = std::max(r.lo, 0.0);
  return r;
}

Interval pow_of(Interval a, Interval b) {
  if (a.is_empty() || b.is_empty()) return Interval::empty();
  if (b.lo == b.hi && std::trunc(b.lo) == b.lo && std::abs(b.lo) < 9007199254740992.0) {
    const double n = b.lo;
    if (n == 0.0) return Interval::point(1.0);  // std::pow(x, 0) = 1 for every x
    if (n > 0.0) return integer_power(a, n);
    return div(Interval::point(1.0), integer_power(a, -n));
  }
  if (a.lo < 0.0 && b.lo != b.hi) return Interval::entire();  // negative bases with integers in b
  a.lo = std::max(a.lo, 0.0);  // a negative base to a fractional power is undefined
  if (a.is_empty()) return Interval::empty();
  // x^y = exp(y·log x) with y·log x bilinear in (y, log x): the extremes lie at the corners.
  double lo = kInf, hi = -kInf;
  for (double x : {a.lo, a.hi})
    for (double y : {b.lo, b.hi}) {
      const double p = std::pow(x, y);
      lo = std::min(lo, p), hi = std::max(hi, p);
    }
  Interval r = libm(lo, hi);
  if (a.lo == 0.0) {  // near x = 0 with y near 0, x^y takes every value in [0, 1]
    if (b.hi > 0.0) r.lo = std::min(r.lo, 0.0);
    if (b.lo < 0.0) r.hi = kInf;
    if (b.contains(0.0)) r = hull(r, {0.0, 1.0});
  }
  r.lo = std::max(r.lo, 0.0);
  return r;
}
}  // namespace

Interval Interval::entire() { return {-kInf, kInf}; }
Interval Interval::empty() { return {kInf, -kInf}; }

double Interval::mid() const {
  if (std::isinf(lo) && std::isinf(hi)) return 0.0;
  if (std::isinf(lo)) return std::min(hi, -1.0) * 2.0 - 1.0;
  if (std::isinf(hi)) return std::max(lo, 1.0) * 2.0 + 1.0;
  return lo + (hi - lo) * 0.5;
}

double Interval::magnitude() const { return std::max(std::abs(lo), std::abs(hi)); }

Interval hull(Interval a, Interval b) {
  if (a.is_empty()) return b;
  if (b.is_empty()) return a;
  return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
}

Interval intersect(Interval a, Interval b) { return {std::max(a.lo, b.lo), std::min(a.hi, b.hi)}; }

Interval widen(Interval a, int ulps) {
  for (int i = 0; i < ulps; ++i) a.lo = down(a.lo), a.hi = up(a.hi);
  return a;
}

Interval negate(Interval a) { return a.is_empty() ? a : Interval{-a.hi, -a.lo}; }

Interval apply_interval(Op op, Interval a, Interval b) {
  if (a.is_empty() || b.is_empty()) return Interval::empty();
  switch (op) {
    case Op::Add: return add(a, b);
    case Op::Sub: return add(a, negate(b));
    case Op::Mul: return mul(a, b);
    case Op::Div: return div(a, b);
    case Op::Pow: return pow_of(a, b);
    default: throw std::invalid_argument("expr: not a binary operation");
  }
}

Interval apply_interval(Func func, Interval a, Interval b) {
  if (a.is_empty() || (arity(func) == 2 && b.is_empty())) return Interval::empty();
  switch (func) {
    case Func::Sin: return sin_of(a);
    case Func::Cos: return cos_of(a);
    case Func::Tan: return tan_of(a);
    case Func::Asin: return increasing(a, -1.0, 1.0, [](double x) { return std::asin(x); });
    case Func::Acos: {  // decreasing on [-1, 1]
      a = intersect(a, {-1.0, 1.0});
      if (a.is_empty()) return Interval::empty();
      return libm(std::acos(a.hi), std::acos(a.lo));
    }
    case Func::Atan: return increasing(a, -kInf, kInf, [](double x) { return std::atan(x); });
    case Func::Sqrt: return sqrt_of(a);
    case Func::Exp: {
      Interval r = increasing(a, -kInf, kInf, [](double x) { return std::exp(x); });
      r.lo = std::max(r.lo, 0.0);
      return r;
    }
    case Func::Log: return increasing(a, 0.0, kInf, [](double x) { return std::log(x); });
    case Func::Abs:
      if (a.lo >= 0.0) return a;
      if (a.hi <= 0.0) return negate(a);
      return {0.0, a.magnitude()};
    case Func::Min: return {std::min(a.lo, b.lo), std::min(a.hi, b.hi)};
    case Func::Max: return {std::max(a.lo, b.lo), std::max(a.hi, b.hi)};
    case Func::Pow: return pow_of(a, b);
    case Func::Sign: return {a.lo > 0.0 ? 1.0 : (a.lo < 0.0 ? -1.0 : 0.0), a.hi > 0.0 ? 1.0 : (a.hi < 0.0 ? -1.0 : 0.0)};
  }
  throw std::invalid_argument("expr: unknown function value");
}

bool defined_everywhere(Op op, Func func, Interval a, Interval b, Interval result) {
  if (result.is_empty() || !std::isfinite(result.lo) || !std::isfinite(result.hi)) return false;
  auto fractional_power_ok = [](Interval base, Interval exponent) {
    const bool integer = exponent.lo == exponent.hi && std::trunc(exponent.lo) == exponent.lo;
    if (!integer && base.lo < 0.0) return false;
    return !(base.contains(0.0) && exponent.lo <= 0.0);
  };
  switch (op) {
    case Op::Div: return !b.contains(0.0);
    case Op::Pow: return fractional_power_ok(a, b);
    case Op::Call: break;
    default: return true;
  }
  switch (func) {
    case Func::Sqrt: return a.lo >= 0.0;
    case Func::Log: return a.lo > 0.0;
    case Func::Asin:
    case Func::Acos: return a.lo >= -1.0 && a.hi <= 1.0;
    case Func::Pow: return fractional_power_ok(a, b);
    default: return true;
  }
}

Interval eval_interval(const Node& node, const Interval (&box)[3]) {
  detail::check_node(node);
  switch (node.op) {
    case Op::Number: return Interval::point(node.value);
    case Op::Var: return box[node.var];
    case Op::Neg: return negate(eval_interval(*node.args[0], box));
    case Op::Add:
    case Op::Sub:
    case Op::Mul:
    case Op::Div:
    case Op::Pow: return apply_interval(node.op, eval_interval(*node.args[0], box), eval_interval(*node.args[1], box));
    case Op::Call: {
      const Interval a = eval_interval(*node.args[0], box);
      const Interval b = node.args.size() > 1 ? eval_interval(*node.args[1], box) : Interval{};
      return apply_interval(node.func, a, b);
    }
  }
  throw std::invalid_argument("expr: unknown op value");
}

}  // namespace tpps::expr
