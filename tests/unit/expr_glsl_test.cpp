// Unit tests of GLSL emission: exact text, float literals, powers, and output size bounds.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "renderer/expr/expr.h"

namespace tpps::expr {
namespace {

const std::string kNames[3] = {"p.x", "p.y", "p.z"};
const std::string kPlainNames[3] = {"u", "v", "w"};

std::string glsl(const std::string& text) { return to_glsl(*parse(text), kNames); }

struct GlslCase {
  const char* text;
  const char* glsl;
};

class ExprGlslTest : public ::testing::TestWithParam<GlslCase> {};

TEST_P(ExprGlslTest, EmitsExpectedText) {
  const GlslCase& c = GetParam();
  EXPECT_EQ(glsl(c.text), c.glsl) << c.text;
}

INSTANTIATE_TEST_SUITE_P(
    Structure, ExprGlslTest,
    ::testing::Values(
        GlslCase{"u", "p.x"}, GlslCase{"u*v*(1-w)", "(p.x*p.y*(1.0-p.z))"},
        GlslCase{"(1-v)*(1-w)", "((1.0-p.y)*(1.0-p.z))"}, GlslCase{"1-u-v-w", "(1.0-p.x-p.y-p.z)"},
        GlslCase{"(1-u-v)*(1-w)", "((1.0-p.x-p.y)*(1.0-p.z))"}, GlslCase{"u*v-w", "((p.x*p.y)-p.z)"},
        GlslCase{"u-(v-w)", "(p.x-(p.y-p.z))"}, GlslCase{"u/v/w", "(p.x/p.y/p.z)"},
        GlslCase{"(u*v)/w", "(p.x*p.y/p.z)"}, GlslCase{"u/(v*w)", "(p.x/(p.y*p.z))"},
        GlslCase{"-u", "(-p.x)"}, GlslCase{"--u", "(-(-p.x))"}, GlslCase{"- -2", "(-(-2.0))"},
        GlslCase{"u*-2", "(p.x*(-2.0))"}, GlslCase{"+u", "p.x"},
        GlslCase{"sin(u+v)", "sin(p.x+p.y)"}, GlslCase{"atan(u)", "atan(p.x)"},
        GlslCase{"max(u, v*w)", "max(p.x, p.y*p.z)"}, GlslCase{"min(u,v)", "min(p.x, p.y)"},
        GlslCase{"abs(u)-sign(v)", "(abs(p.x)-sign(p.y))"},
        GlslCase{"sqrt(exp(u)*log(v))", "sqrt(exp(p.x)*log(p.y))"},
        GlslCase{"asin(u)+acos(v)+tan(w)", "(asin(p.x)+acos(p.y)+tan(p.z))"}));

INSTANTIATE_TEST_SUITE_P(
    Powers, ExprGlslTest,
    ::testing::Values(
        GlslCase{"u^2", "(p.x*p.x)"}, GlslCase{"u^3", "(p.x*p.x*p.x)"},
        GlslCase{"u^8", "(p.x*p.x*p.x*p.x*p.x*p.x*p.x*p.x)"}, GlslCase{"u^1", "p.x"},
        GlslCase{"u^0", "1.0"}, GlslCase{"u^-1", "(1.0/p.x)"}, GlslCase{"u^-2", "(1.0/(p.x*p.x))"},
        GlslCase{"-u^2", "(-(p.x*p.x))"}, GlslCase{"(-u)^2", "((-p.x)*(-p.x))"},
        GlslCase{"(u+v)^2", "((p.x+p.y)*(p.x+p.y))"}, GlslCase{"u^(4/2)", "(p.x*p.x)"},
        GlslCase{"pow(u, 2)", "(p.x*p.x)"}, GlslCase{"pow(u, -3)", "(1.0/(p.x*p.x*p.x))"},
        GlslCase{"2^-1", "(1.0/2.0)"}, GlslCase{"u^9", "(sign(p.x)*pow(abs(p.x), 9.0))"},
        GlslCase{"u^10", "pow(abs(p.x), 10.0)"}, GlslCase{"u^-10", "pow(abs(p.x), (-10.0))"},
        GlslCase{"u^0.5", "pow(p.x, 0.5)"}, GlslCase{"u^v", "pow(p.x, p.y)"},
        GlslCase{"u^(v+1)", "pow(p.x, p.y+1.0)"}, GlslCase{"pow(u, 1/3)", "pow(p.x, 1.0/3.0)"},
        GlslCase{"(u^2)^2", "((p.x*p.x)*(p.x*p.x))"}, GlslCase{"u^2^2", "(p.x*p.x*p.x*p.x)"}));

INSTANTIATE_TEST_SUITE_P(
    Literals, ExprGlslTest,
    ::testing::Values(GlslCase{"1", "1.0"}, GlslCase{"0", "0.0"}, GlslCase{"2.5", "2.5"},
                      GlslCase{"25000", "25000.0"}, GlslCase{"1e-3", "0.00100000005"},
                      GlslCase{"0.1", "0.100000001"}, GlslCase{"1e10", "1e+10"},
                      GlslCase{"123456789", "123456792.0"}, GlslCase{"3.4e38", "3.39999995e+38"},
                      GlslCase{"pi", "3.14159274"}, GlslCase{"1e-50", "0.0"},
                      GlslCase{"1.5e-7", "1.50000005e-07"}));

TEST(ExprGlslLiteralTest, NegativeBuilderNumbersAreParenthesised) {
  EXPECT_EQ(to_glsl(*number(-2), kNames), "(-2.0)");
  EXPECT_EQ(to_glsl(*number(-0.5), kNames), "(-0.5)");
  EXPECT_EQ(to_glsl(*binary(Op::Pow, number(-2), number(2)), kNames), "((-2.0)*(-2.0))");
  EXPECT_EQ(to_glsl(*binary(Op::Sub, variable(0), number(-1)), kNames), "(p.x-(-1.0))");
}

// Every literal must be a valid GLSL float (a '.' or an exponent) that rounds to the same float
// as the double it came from.
TEST(ExprGlslLiteralTest, LiteralsRoundToTheSameFloat) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> mantissa(1.0, 10.0);
  std::uniform_int_distribution<int> exponent(-40, 38);
  std::vector<double> values = {0.0, 1.0, 0.1, 1.0 / 3.0, 16777217.0, 3.4028234663852886e38,
                                1.17549435e-38, 1e-45, 0.30000000000000004};
  for (int i = 0; i < 2000; ++i) values.push_back(mantissa(rng) * std::pow(10.0, exponent(rng)));
  for (double d : values) {
    if (std::fabs(d) > 3.4028234663852886e38) continue;
    for (double x : {d, -d}) {
      std::string text = to_glsl(*number(x), kNames);
      const bool negative = std::signbit(static_cast<float>(x));
      if (negative) {
        ASSERT_EQ(text.substr(0, 2), "(-") << text;
        ASSERT_EQ(text.back(), ')') << text;
        text = text.substr(2, text.size() - 3);
      }
      ASSERT_NE(text.find_first_of(".e"), std::string::npos) << text;
      ASSERT_EQ(text.find_first_not_of("0123456789.e+-"), std::string::npos) << text;
      float parsed = 0;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), parsed);
      ASSERT_EQ(ec, std::errc()) << text;
      ASSERT_EQ(end, text.data() + text.size()) << text;
      EXPECT_EQ(negative ? -parsed : parsed, static_cast<float>(x)) << x << " -> " << text;
    }
  }
}

TEST(ExprGlslTest, VariableNamesAreInsertedVerbatim) {
  const std::string names[3] = {"uvw.x", "coords[1]", "t"};
  EXPECT_EQ(to_glsl(*parse("u*v+w^2"), names), "((uvw.x*coords[1])+(t*t))");
}

TEST(ExprGlslTest, NeverEmitsDecrementOrIncrementTokens) {
  for (const char* text : {"--u", "u--v", "u- -v", "-(-(-u))", "u+-v", "u-(-2)", "---u^2"}) {
    const std::string out = glsl(text);
    EXPECT_EQ(out.find("--"), std::string::npos) << text << " -> " << out;
    EXPECT_EQ(out.find("++"), std::string::npos) << text << " -> " << out;
  }
}

// The emitted GLSL, with u v w as variable names, is itself in the expression language
// (sign, pow, abs, float literals), so re-parsing it checks the emitted precedence.
TEST(ExprGlslTest, EmittedTextEvaluatesLikeTheExpression) {
  const std::vector<std::string> exprs = {
      "u*v*(1-w)",      "(1-u-v)*(1-w)", "1-u-v-w",           "u-(v-w)",      "u/v/w",
      "u/(v*w)",        "-u^2",          "(-u)^3",            "2^-u",         "u^-3",
      "(u-v)^9",        "(u-v)^10",      "(v-u)^-9",          "u^v^w",        "pow(u, 0.5)",
      "sin(u)*cos(v)",  "tan(w)",        "atan(u-v)",         "asin(u)+acos(v)",
      "sqrt(u+v)",      "exp(-w)",       "log(u+1)",          "abs(u-v)",     "min(u,v)-max(v,w)",
      "sign(u-v)*w",    "--u",           "u*-2+0.1",          "pi*u^2/4",     "(u+v)^2^2"};
  const double points[][3] = {{0.3, 0.7, 0.2}, {0.9, 0.1, 0.5}, {0.45, 0.6, 0.85}};
  for (const std::string& text : exprs) {
    const NodePtr e = parse(text);
    const NodePtr from_glsl = parse(to_glsl(*e, kPlainNames));
    for (const auto& p : points) {
      const double want = eval(*e, p[0], p[1], p[2]);
      const double got = eval(*from_glsl, p[0], p[1], p[2]);
      EXPECT_NEAR(got, want, 1e-6 * std::max(1.0, std::fabs(want)))
          << text << " -> " << to_glsl(*e, kPlainNames);
    }
  }
}

TEST(ExprGlslTest, NestedPowersStayBoundedInSize) {
  // ((((u^8)^8)^8)...)^8: repeating the base text at every level would grow as 8^depth.
  std::string text = "u";
  for (int i = 0; i < 30; ++i) text = "(" + text + ")^8";
  const NodePtr e = parse(text);
  const std::string out = to_glsl(*e, kNames);
  EXPECT_LT(out.size(), 10000u);
  EXPECT_NE(out.find("pow(abs("), std::string::npos);
  // The derivative is bounded too (each level mentions the base a fixed number of times).
  EXPECT_LT(to_glsl(*derivative(e, 0), kNames).size(), 200000u);
  // And the same expression with small bases is still multiplied out exactly.
  EXPECT_DOUBLE_EQ(eval(*parse(to_glsl(*parse("((u^2)^2)^2"), kPlainNames)), 1.5, 0, 0),
                   std::pow(1.5, 8));
}

TEST(ExprGlslTest, LongBaseUsesPowOfAbsInsteadOfRepeating) {
  // A base over 128 bytes of GLSL is not repeated; the sign is restored for odd exponents.
  std::string base = "u";
  for (int i = 0; i < 70; ++i) base += "+v";
  const std::string even = to_glsl(*parse("(" + base + ")^2"), kPlainNames);
  const std::string odd = to_glsl(*parse("(" + base + ")^3"), kPlainNames);
  EXPECT_EQ(even.rfind("pow(abs(", 0), 0u) << even;
  EXPECT_EQ(even.substr(even.size() - 6), ", 2.0)") << even;
  EXPECT_EQ(odd.rfind("(sign(", 0), 0u) << odd;
  const NodePtr back = parse(odd);
  EXPECT_NEAR(eval(*back, -50, 0.5, 0), std::pow(-50 + 70 * 0.5, 3), 1e-6);
}

}  // namespace
}  // namespace tpps::expr
