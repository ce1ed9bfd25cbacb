// Unit tests of symbolic derivatives: central finite differences and simplified forms.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "renderer/expr/expr.h"

namespace tpps::expr {
namespace {

// Central difference of `e` along `var` at p, step h (error O(h^2) + O(eps/h)).
double central_difference(const Node& e, int var, const double (&p)[3], double h = 1e-5) {
  double lo[3] = {p[0], p[1], p[2]};
  double hi[3] = {p[0], p[1], p[2]};
  lo[var] -= h;
  hi[var] += h;
  return (eval(e, hi[0], hi[1], hi[2]) - eval(e, lo[0], lo[1], lo[2])) / (2 * h);
}

// Each expression is smooth on [0.15, 0.85]^3 (kinks of abs/min/max lie outside it).
const std::vector<std::string> kSmooth = {
    // The point-calculus presets.
    "u*v*(1-w)", "(1-v)*(1-w)", "(1-u)*v*(1-w)", "w", "u*v-w", "1-u-v-w", "(1-u-v)*(1-w)",
    // Arithmetic, powers and every function.
    "u^2*v^3 - w^-2", "u/v + v/(w+1)", "(u*v)^3/(1+w^2)", "-u^2 + --v - +w", "2^-u * 3",
    "u^v", "(u+1)^(v*w)", "u^v^w", "pow(u, 2.5) + pow(2, v)", "u^(1/3) * pi",
    "sin(u*v) + cos(w)", "tan(u)*w", "asin(u/2) + acos(v/2)", "atan(u*v*w)",
    "sqrt(u+v+w)", "exp(-u^2)*log(v+1)", "log(u)/log(v+2)", "exp(sin(u))*sqrt(v)",
    "abs(u-1)*v", "abs(sin(u)+1)*w", "min(u, v+1)*w", "max(u, v+1)-w", "min(u*v, 2)+max(w, -1)",
    "sign(u-1)*u", "(u-v)^9", "(v+1)^-10", "u^12 - w", "1/(1+exp(-10*(u-v)))",
};

class ExprDerivativeTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ExprDerivativeTest, MatchesCentralDifferences) {
  const NodePtr e = parse(GetParam());
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> coord(0.15, 0.85);
  const NodePtr d[3] = {derivative(e, 0), derivative(e, 1), derivative(e, 2)};
  for (int i = 0; i < 8; ++i) {
    const double p[3] = {coord(rng), coord(rng), coord(rng)};
    for (int var = 0; var < 3; ++var) {
      const double want = central_difference(*e, var, p);
      const double got = eval(*d[var], p[0], p[1], p[2]);
      EXPECT_NEAR(got, want, 1e-6 * std::max(1.0, std::fabs(want)))
          << GetParam() << " d/d" << "uvw"[var] << " = " << to_string(*d[var]) << " at ("
          << p[0] << ", " << p[1] << ", " << p[2] << ")";
    }
  }
}

TEST_P(ExprDerivativeTest, SecondDerivativesMatchDifferencesOfTheFirst) {
  const NodePtr e = parse(GetParam());
  const double p[3] = {0.37, 0.61, 0.29};
  for (int a = 0; a < 3; ++a) {
    const NodePtr da = derivative(e, a);
    for (int b = 0; b < 3; ++b) {
      const NodePtr dab = derivative(da, b);
      const double want = central_difference(*da, b, p);
      const double got = eval(*dab, p[0], p[1], p[2]);
      EXPECT_NEAR(got, want, 1e-5 * std::max(1.0, std::fabs(want)))
          << GetParam() << " d2/d" << "uvw"[a] << "d" << "uvw"[b];
    }
  }
}

TEST_P(ExprDerivativeTest, DerivativeTextReparsesAndEmitsGlsl) {
  const NodePtr e = parse(GetParam());
  const std::string names[3] = {"u", "v", "w"};
  const double p[3] = {0.42, 0.33, 0.71};
  for (int var = 0; var < 3; ++var) {
    const NodePtr d = derivative(e, var);
    const double want = eval(*d, p[0], p[1], p[2]);
    const double via_text = eval(*parse(to_string(*d)), p[0], p[1], p[2]);
    EXPECT_DOUBLE_EQ(via_text, want) << to_string(*d);
    const double via_glsl = eval(*parse(to_glsl(*d, names)), p[0], p[1], p[2]);
    EXPECT_NEAR(via_glsl, want, 1e-5 * std::max(1.0, std::fabs(want))) << to_glsl(*d, names);
  }
}

INSTANTIATE_TEST_SUITE_P(Expressions, ExprDerivativeTest, ::testing::ValuesIn(kSmooth));

struct SimplifiedCase {
  const char* text;
  int var;
  const char* derivative;
};

class ExprSimplifyTest : public ::testing::TestWithParam<SimplifiedCase> {};

TEST_P(ExprSimplifyTest, DerivativeIsSimplified) {
  const SimplifiedCase& c = GetParam();
  EXPECT_EQ(to_string(*derivative(parse(c.text), c.var)), c.derivative)
      << c.text << " d/d" << "uvw"[c.var];
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ExprSimplifyTest,
    ::testing::Values(
        SimplifiedCase{"u", 0, "1"}, SimplifiedCase{"u", 1, "0"}, SimplifiedCase{"7", 2, "0"},
        SimplifiedCase{"pi*sin(2)", 0, "0"}, SimplifiedCase{"u+0", 0, "1"},
        SimplifiedCase{"u-0", 0, "1"}, SimplifiedCase{"0-u", 0, "(-1)"},
        SimplifiedCase{"0*u", 0, "0"}, SimplifiedCase{"1*u", 0, "1"},
        SimplifiedCase{"--u", 0, "1"}, SimplifiedCase{"-u", 0, "(-1)"},
        SimplifiedCase{"u*v*(1-w)", 0, "(v*(1-w))"}, SimplifiedCase{"u*v*(1-w)", 1, "(u*(1-w))"},
        SimplifiedCase{"u*v*(1-w)", 2, "(-(u*v))"}, SimplifiedCase{"1-u-v-w", 1, "(-1)"},
        SimplifiedCase{"(1-v)*(1-w)", 0, "0"}, SimplifiedCase{"(1-v)*(1-w)", 1, "(w-1)"},
        SimplifiedCase{"u*v-w", 2, "(-1)"}, SimplifiedCase{"w", 2, "1"},
        SimplifiedCase{"u^2", 0, "(2*u)"}, SimplifiedCase{"u^3", 0, "(3*(u^2))"},
        SimplifiedCase{"u^1", 0, "1"}, SimplifiedCase{"u^0", 0, "0"},
        SimplifiedCase{"-u^2", 0, "((-2)*u)"}, SimplifiedCase{"u^-1", 0, "(-(u^(-2)))"},
        SimplifiedCase{"3*u^2", 0, "(6*u)"}, SimplifiedCase{"u/2", 0, "0.5"},
        SimplifiedCase{"2/u", 0, "((-2)/(u^2))"}, SimplifiedCase{"u/v", 0, "(1/v)"},
        SimplifiedCase{"u/v", 1, "(-(u/(v^2)))"}, SimplifiedCase{"u^v", 0, "((u^v)*(v/u))"},
        SimplifiedCase{"u^v", 1, "((u^v)*log(u))"},
        SimplifiedCase{"2^v", 1, "(0.6931471805599453*(2^v))"},
        SimplifiedCase{"sin(u)", 0, "cos(u)"}, SimplifiedCase{"cos(u)", 0, "(-sin(u))"},
        SimplifiedCase{"tan(u)", 0, "(1/(cos(u)^2))"},
        SimplifiedCase{"asin(u)", 0, "(1/sqrt(1-(u^2)))"},
        SimplifiedCase{"acos(u)", 0, "(-(1/sqrt(1-(u^2))))"},
        SimplifiedCase{"atan(u)", 0, "(1/(1+(u^2)))"},
        SimplifiedCase{"sqrt(u)", 0, "(1/(2*sqrt(u)))"}, SimplifiedCase{"exp(u)", 0, "exp(u)"},
        SimplifiedCase{"log(u)", 0, "(1/u)"}, SimplifiedCase{"abs(u)", 0, "sign(u)"},
        SimplifiedCase{"sign(u)", 0, "0"}, SimplifiedCase{"sin(2*u)", 0, "(2*cos(2*u))"},
        SimplifiedCase{"min(u,v)", 0, "((1-sign(u-v))/2)"},
        SimplifiedCase{"min(u,v)", 1, "((1+sign(u-v))/2)"},
        SimplifiedCase{"max(u,v)", 0, "((1+sign(u-v))/2)"},
        SimplifiedCase{"max(u,v)", 2, "0"}, SimplifiedCase{"pow(u,2)", 0, "(2*u)"}));

TEST(ExprDerivativeKinkTest, MinMaxAbsAtTheKinkAverageBothSides) {
  // At a == b, d min(a,b) is the mean of a' and b'; d|x| at 0 is sign(0) = 0.
  const NodePtr m = parse("min(2*u, u+v)");
  EXPECT_DOUBLE_EQ(eval(*derivative(m, 0), 1, 1, 0), 1.5);  // (2 + 1) / 2
  EXPECT_DOUBLE_EQ(eval(*derivative(m, 1), 1, 1, 0), 0.5);  // (0 + 1) / 2
  EXPECT_DOUBLE_EQ(eval(*derivative(m, 0), 0.5, 1, 0), 2.0);  // 2u < u+v: the 2u branch
  EXPECT_DOUBLE_EQ(eval(*derivative(m, 0), 2, 1, 0), 1.0);    // u+v branch
  const NodePtr x = parse("max(2*u, u+v)");
  EXPECT_DOUBLE_EQ(eval(*derivative(x, 0), 0.5, 1, 0), 1.0);
  EXPECT_DOUBLE_EQ(eval(*derivative(x, 0), 2, 1, 0), 2.0);
  EXPECT_DOUBLE_EQ(eval(*derivative(parse("abs(u)"), 0), 0, 0, 0), 0.0);
  EXPECT_DOUBLE_EQ(eval(*derivative(parse("abs(u)"), 0), -3, 0, 0), -1.0);
}

TEST(ExprDerivativeKinkTest, RejectsBadVariable) {
  EXPECT_THROW(derivative(parse("u"), 3), std::invalid_argument);
  EXPECT_THROW(derivative(parse("u"), -1), std::invalid_argument);
  EXPECT_THROW(derivative(nullptr, 0), std::invalid_argument);
}

TEST(ExprDerivativeKinkTest, NestedMinMaxStaysLinearInSize) {
  // Each operand's derivative appears once, so 30 nested min/max calls do not blow up.
  // At (0.5, 0.7) every max(x, -v*k) and min(x, v*k) picks x, so the whole thing is u.
  std::string text = "u";
  for (int i = 0; i < 30; ++i) {
    const std::string k = std::to_string(i + 2);
    text = i % 2 ? "min(" + text + ", v*" + k + ")" : "max(" + text + ", -v*" + k + ")";
  }
  const NodePtr e = parse(text);
  const NodePtr d = derivative(e, 0);
  EXPECT_LT(to_string(*d).size(), 100000u);
  EXPECT_DOUBLE_EQ(eval(*d, 0.5, 0.7, 0), 1.0);
  EXPECT_DOUBLE_EQ(eval(*derivative(e, 1), 0.5, 0.7, 0), 0.0);
}

TEST(ExprDerivativeKinkTest, LongProductChain) {
  // d/du u^50 written as a 50-factor product: 50 u^49.
  std::string text = "u";
  for (int i = 1; i < 50; ++i) text += "*u";
  const NodePtr d = derivative(parse(text), 0);
  EXPECT_NEAR(eval(*d, 1.01, 0, 0), 50 * std::pow(1.01, 49), 1e-9);
  const std::string names[3] = {"u", "v", "w"};
  EXPECT_NE(to_glsl(*d, names).find("u*u"), std::string::npos);
}

TEST(ExprDerivativeKinkTest, SharedSubtreesAreDifferentiatedOnce) {
  // A DAG with 40 levels of doubling sharing: x_{k+1} = x_k * x_k. Without memoisation this
  // would take 2^40 steps; the value is u^(2^40) so evaluate at u = 1.
  NodePtr x = variable(0);
  for (int i = 0; i < 40; ++i) x = binary(Op::Mul, x, x);
  const NodePtr d = derivative(x, 0);
  EXPECT_EQ(d->op, Op::Add);
}

}  // namespace
}  // namespace tpps::expr
