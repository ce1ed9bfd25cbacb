// Interval arithmetic (renderer/expr/interval.h) against the double evaluation it must enclose:
// seeded random expressions over the whole language, random boxes, points inside each box —
// every finite double value must lie inside the enclosure, from the tree (eval_interval) and from
// the tape (Tape::eval_box). The same check is shown to fail for an enclosure that only looks at
// the box's corners, so its zero can fail. Plus the polynomial expansion's identities.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "renderer/expr/interval.h"
#include "renderer/expr/polynomial.h"
#include "renderer/expr/tape.h"

namespace tpps::expr {
namespace {

// A random expression of depth ≤ `depth` over u, v, w: every op and function, small numbers.
NodePtr random_expr(std::mt19937& rng, int depth) {
  std::uniform_int_distribution<int> pick(0, depth <= 0 ? 1 : 9);
  switch (pick(rng)) {
    case 0: return number(std::uniform_real_distribution<double>(-3, 3)(rng));
    case 1: return variable(std::uniform_int_distribution<int>(0, 2)(rng));
    case 2: return binary(Op::Add, random_expr(rng, depth - 1), random_expr(rng, depth - 1));
    case 3: return binary(Op::Sub, random_expr(rng, depth - 1), random_expr(rng, depth - 1));
    case 4: return binary(Op::Mul, random_expr(rng, depth - 1), random_expr(rng, depth - 1));
    case 5: return binary(Op::Div, random_expr(rng, depth - 1), random_expr(rng, depth - 1));
    case 6: return binary(Op::Pow, random_expr(rng, depth - 1),
                          number(std::uniform_int_distribution<int>(-3, 5)(rng) * (rng() % 4 == 0 ? 0.5 : 1.0)));
    case 7: return negate(random_expr(rng, depth - 1));
    default: {
      const Func f = static_cast<Func>(std::uniform_int_distribution<int>(0, 13)(rng));
      std::vector<NodePtr> args{random_expr(rng, depth - 1)};
      if (arity(f) == 2) args.push_back(random_expr(rng, depth - 1));
      return call(f, std::move(args));
    }
  }
}

// The double value of `n`, NaN where any subexpression is undefined (std::fmin would skip a NaN
// operand; the enclosures cover the points where every subexpression has a value).
double strict_eval(const Node& n, const double (&p)[3]) {
  if (n.op == Op::Number) return n.value;
  if (n.op == Op::Var) return p[n.var];
  double a[2] = {0.0, 0.0};
  for (std::size_t i = 0; i < n.args.size(); ++i)
    if (a[i] = strict_eval(*n.args[i], p); std::isnan(a[i])) return NAN;
  if (n.op == Op::Neg) return -a[0];
  if (n.op == Op::Call) {
    std::vector<NodePtr> args;
    for (std::size_t i = 0; i < n.args.size(); ++i) args.push_back(std::make_shared<Node>(Node{Op::Number, a[i]}));
    return eval(Node{Op::Call, 0.0, 0, n.func, args}, 0, 0, 0);
  }
  return eval(Node{n.op, 0.0, 0, Func::Sin,
                   {std::make_shared<Node>(Node{Op::Number, a[0]}), std::make_shared<Node>(Node{Op::Number, a[1]})}},
              0, 0, 0);
}

// Points where the double value of `e` falls outside `enclose(box)` by more than its own rounding
// (a few ulps: eval rounds too, the enclosure holds the real value).
template <class Enclose>
int violations(const NodePtr& e, const Interval (&box)[3], Enclose enclose, std::mt19937& rng) {
  const Interval r = enclose(box);
  int bad = 0;
  std::uniform_real_distribution<double> t(0.0, 1.0);
  for (int i = 0; i < 48; ++i) {
    double p[3];
    for (int k = 0; k < 3; ++k) {
      const double s = i < 8 ? ((i >> k) & 1) : t(rng);  // the corners first
      p[k] = box[k].lo + s * (box[k].hi - box[k].lo);
    }
    const double x = strict_eval(*e, p);
    if (!std::isfinite(x)) continue;
    const double slack = 1e-12 * (1.0 + std::abs(x));
    if (r.is_empty() || x < r.lo - slack || x > r.hi + slack) {
      if (bad == 0 && std::getenv("TPPS_INTERVAL_DEBUG"))
        std::fprintf(stderr, "%s at (%.17g, %.17g, %.17g) = %.17g outside [%.17g, %.17g]\n", to_string(*e).c_str(), p[0],
                     p[1], p[2], x, r.lo, r.hi);
      ++bad;
    }
  }
  return bad;
}

void random_box(std::mt19937& rng, Interval (&box)[3]) {
  std::uniform_real_distribution<double> at(-4, 4), width(0, 1);
  for (Interval& b : box) {
    const double lo = at(rng), w = std::pow(width(rng), 3) * 3;  // many narrow boxes, some wide
    b = {lo, lo + w};
  }
}

TEST(Interval, EnclosesEveryDoubleValueOfRandomExpressions) {
  std::mt19937 rng(20261217);
  int tree_bad = 0, tape_bad = 0, checked = 0;
  for (int n = 0; n < 3000; ++n) {
    const NodePtr e = random_expr(rng, 4);
    Tape tape;
    const int slot = tape.add(e);
    std::vector<Interval> regs;
    for (int b = 0; b < 3; ++b) {
      Interval box[3];
      random_box(rng, box);
      tree_bad += violations(e, box, [&](const Interval (&x)[3]) { return eval_interval(*e, x); }, rng);
      tape_bad += violations(e, box, [&](const Interval (&x)[3]) {
        tape.eval_box(x, regs);
        return regs[static_cast<std::size_t>(slot)];
      }, rng);
      ++checked;
    }
  }
  EXPECT_EQ(tree_bad, 0);
  EXPECT_EQ(tape_bad, 0);
  EXPECT_EQ(checked, 9000);
}

TEST(Interval, TheCheckFailsForAnEnclosureFromTheCornersOnly) {
  // The hull of the values at the box's corners misses interior extrema (sin over [1, 2], u·(1−u)).
  std::mt19937 rng(7);
  int bad = 0;
  for (int n = 0; n < 300; ++n) {
    const NodePtr e = random_expr(rng, 4);
    Interval box[3];
    random_box(rng, box);
    bad += violations(e, box, [&](const Interval (&x)[3]) {
      Interval r = Interval::empty();
      for (int c = 0; c < 8; ++c) {
        const double v = eval(*e, c & 1 ? x[0].hi : x[0].lo, c & 2 ? x[1].hi : x[1].lo, c & 4 ? x[2].hi : x[2].lo);
        if (std::isfinite(v)) r = hull(r, Interval::point(v));
      }
      return r;
    }, rng);
  }
  EXPECT_GT(bad, 50);
}

TEST(Interval, FunctionsAtTheirExtremaAndPoles) {
  EXPECT_EQ(apply_interval(Func::Sin, {1.0, 2.0}).hi, 1.0);        // π/2 inside
  EXPECT_EQ(apply_interval(Func::Cos, {3.0, 3.3}).lo, -1.0);       // π inside
  EXPECT_LT(apply_interval(Func::Sin, {0.1, 0.2}).hi, 0.2);        // monotone piece: tight
  EXPECT_TRUE(std::isinf(apply_interval(Func::Tan, {1.5, 1.6}).hi));  // pole at π/2
  EXPECT_TRUE(std::isinf(apply_interval(Op::Div, {1.0, 1.0}, {-1.0, 1.0}).hi));
  const Interval r = apply_interval(Func::Sqrt, {-1.0, 4.0});
  EXPECT_EQ(r.lo, 0.0);
  EXPECT_EQ(r.hi, 2.0);  // exact: not widened
  const Interval sq = apply_interval(Op::Pow, {-2.0, 1.0}, Interval::point(2.0));
  EXPECT_EQ(sq.lo, 0.0);
  EXPECT_GE(sq.hi, 4.0);
  EXPECT_TRUE(apply_interval(Func::Asin, {2.0, 3.0}).is_empty());  // undefined everywhere
}

TEST(Interval, RoundsOutwardOnlyWhereInexact) {
  const Interval exact = apply_interval(Op::Add, Interval::point(1.0), Interval::point(2.0));
  EXPECT_EQ(exact.lo, 3.0);
  EXPECT_EQ(exact.hi, 3.0);
  // 0.1 + 0.2 rounds up to 0.30000000000000004: the real sum lies just below it.
  const Interval r = apply_interval(Op::Add, Interval::point(0.1), Interval::point(0.2));
  EXPECT_LT(r.lo, 0.1 + 0.2);
  EXPECT_EQ(r.hi, 0.1 + 0.2);
  const Interval third = apply_interval(Op::Div, Interval::point(1.0), Interval::point(3.0));
  EXPECT_LT(third.lo, third.hi);
  EXPECT_EQ(std::nextafter(third.lo, 1.0), third.hi);  // one ulp apart, 1/3 between
}

TEST(Polynomial, CancellationThatIntervalsCannotSee) {
  AtomTable atoms;
  // The prism preset's weights on its top face w = 1, weighted by the height of A, B, C.
  const auto p = to_polynomial(parse("-(u*v-w) - (1-v) - (1-u)*v"), atoms);
  ASSERT_TRUE(p);
  EXPECT_LE(restrict_to(*p, 2, 1, atoms).norm(atoms) + p->error, 1e-14);
  EXPECT_GT(p->norm(atoms), 0.5);  // but not identically 0 off the face (it is w - 1 + ... )
  // Atoms: equal subtrees are one atom and cancel.
  const auto q = to_polynomial(parse("w*(1+exp(-u)) - w - w*exp(-u)"), atoms);
  ASSERT_TRUE(q);
  EXPECT_TRUE(q->terms.empty());
  EXPECT_LE(q->error, 1e-14);
  // sin² + cos² is not an identity of polynomials in atoms: it stays (the interval search decides).
  const auto t = to_polynomial(parse("sin(u)^2 + cos(u)^2 - 1"), atoms);
  ASSERT_TRUE(t);
  EXPECT_FALSE(t->terms.empty());
  // A pole makes the atom unbounded: no expansion.
  EXPECT_FALSE(to_polynomial(parse("1/(u-0.5)"), atoms));
}

}  // namespace
}  // namespace tpps::expr
