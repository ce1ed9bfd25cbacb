// Unit tests of the weight-expression language: parsing, evaluation, builders and to_string.
#include "renderer/expr/expr.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace tpps::expr {
namespace {

double value_of(const std::string& text, double u = 0.0, double v = 0.0, double w = 0.0) {
  return eval(*parse(text), u, v, w);
}

struct ValueCase {
  const char* text;
  double u, v, w;
  double expected;
};

class ExprValueTest : public ::testing::TestWithParam<ValueCase> {};

TEST_P(ExprValueTest, EvaluatesToHandComputedValue) {
  const ValueCase& c = GetParam();
  EXPECT_NEAR(value_of(c.text, c.u, c.v, c.w), c.expected, 1e-12) << c.text;
}

constexpr double kPi = std::numbers::pi;

INSTANTIATE_TEST_SUITE_P(
    Numbers, ExprValueTest,
    ::testing::Values(ValueCase{"123", 0, 0, 0, 123.0}, ValueCase{"1.5", 0, 0, 0, 1.5},
                      ValueCase{".5", 0, 0, 0, 0.5}, ValueCase{"1.", 0, 0, 0, 1.0},
                      ValueCase{"1e-3", 0, 0, 0, 0.001}, ValueCase{"2.5E+4", 0, 0, 0, 25000.0},
                      ValueCase{"7e2", 0, 0, 0, 700.0}, ValueCase{"0.25e1", 0, 0, 0, 2.5},
                      ValueCase{"007", 0, 0, 0, 7.0}, ValueCase{"1e-400", 0, 0, 0, 0.0},
                      ValueCase{"3.4e38", 0, 0, 0, 3.4e38}, ValueCase{"pi", 0, 0, 0, kPi},
                      ValueCase{" \t1 +\n2\r ", 0, 0, 0, 3.0}));

INSTANTIATE_TEST_SUITE_P(
    Precedence, ExprValueTest,
    ::testing::Values(ValueCase{"1+2*3", 0, 0, 0, 7.0}, ValueCase{"(1+2)*3", 0, 0, 0, 9.0},
                      ValueCase{"10-4-3", 0, 0, 0, 3.0}, ValueCase{"8/4/2", 0, 0, 0, 1.0},
                      ValueCase{"2*3^2", 0, 0, 0, 18.0}, ValueCase{"2^3^2", 0, 0, 0, 512.0},
                      ValueCase{"(2^3)^2", 0, 0, 0, 64.0}, ValueCase{"-2^2", 0, 0, 0, -4.0},
                      ValueCase{"(-2)^2", 0, 0, 0, 4.0}, ValueCase{"2^-1", 0, 0, 0, 0.5},
                      ValueCase{"2^-1^2", 0, 0, 0, 0.5}, ValueCase{"-u^2", 3, 0, 0, -9.0},
                      ValueCase{"(-u)^2", 3, 0, 0, 9.0}, ValueCase{"--u", 3, 0, 0, 3.0},
                      ValueCase{"+u", 3, 0, 0, 3.0}, ValueCase{"-+-u", 3, 0, 0, 3.0},
                      ValueCase{"u*-2", 3, 0, 0, -6.0}, ValueCase{"u- -v", 3, 4, 0, 7.0},
                      ValueCase{"1-u/v*w", 1, 2, 3, -0.5}, ValueCase{"u^v^w", 2, 3, 2, 512.0},
                      ValueCase{"0^0", 0, 0, 0, 1.0}, ValueCase{"2^0.5", 0, 0, 0, std::sqrt(2.0)}));

INSTANTIATE_TEST_SUITE_P(
    Functions, ExprValueTest,
    ::testing::Values(
        ValueCase{"sin(pi/2)", 0, 0, 0, 1.0}, ValueCase{"cos(0)", 0, 0, 0, 1.0},
        ValueCase{"cos(pi)", 0, 0, 0, -1.0}, ValueCase{"tan(pi/4)", 0, 0, 0, 1.0},
        ValueCase{"asin(1)", 0, 0, 0, kPi / 2}, ValueCase{"acos(-1)", 0, 0, 0, kPi},
        ValueCase{"atan(1)", 0, 0, 0, kPi / 4}, ValueCase{"sqrt(16)", 0, 0, 0, 4.0},
        ValueCase{"exp(0)", 0, 0, 0, 1.0}, ValueCase{"log(exp(2))", 0, 0, 0, 2.0},
        ValueCase{"abs(-3)", 0, 0, 0, 3.0}, ValueCase{"abs(u)", 2.5, 0, 0, 2.5},
        ValueCase{"min(2,3)", 0, 0, 0, 2.0}, ValueCase{"max(2,3)", 0, 0, 0, 3.0},
        ValueCase{"min(u, v)", 0.25, -1, 0, -1.0}, ValueCase{"pow(2,10)", 0, 0, 0, 1024.0},
        ValueCase{"pow(u, 1/2)", 9, 0, 0, 3.0}, ValueCase{"sign(-5)", 0, 0, 0, -1.0},
        ValueCase{"sign(0)", 0, 0, 0, 0.0}, ValueCase{"sign(u)", 0.1, 0, 0, 1.0},
        ValueCase{"sqrt( u*u + v*v )", 3, 4, 0, 5.0}));

// The point-calculus presets at a hand-evaluated point (u, v, w) = (0.5, 0.4, 0.25).
INSTANTIATE_TEST_SUITE_P(
    Presets, ExprValueTest,
    ::testing::Values(ValueCase{"u*v*(1-w)", 0.5, 0.4, 0.25, 0.15},
                      ValueCase{"(1-v)*(1-w)", 0.5, 0.4, 0.25, 0.45},
                      ValueCase{"(1-u)*v*(1-w)", 0.5, 0.4, 0.25, 0.15},
                      ValueCase{"w", 0.5, 0.4, 0.25, 0.25},
                      ValueCase{"u*v-w", 0.5, 0.4, 0.25, -0.05},
                      ValueCase{"1-u-v-w", 0.5, 0.4, 0.25, -0.15},
                      ValueCase{"(1-u-v)*(1-w)", 0.5, 0.4, 0.25, 0.075}));

TEST(ExprParseTest, NonIntegerPowerOfNegativeBaseIsNaNLikeStdPow) {
  EXPECT_TRUE(std::isnan(value_of("(-8)^(1/3)")));
  EXPECT_TRUE(std::isnan(value_of("sqrt(-1)")));
}

TEST(ExprParseTest, BuildsTheExpectedTreeShapes) {
  // -u^2 is Neg(Pow(u, 2)).
  NodePtr e = parse("-u^2");
  ASSERT_EQ(e->op, Op::Neg);
  ASSERT_EQ(e->args[0]->op, Op::Pow);
  EXPECT_EQ(e->args[0]->args[0]->op, Op::Var);
  EXPECT_EQ(e->args[0]->args[0]->var, 0);
  EXPECT_EQ(e->args[0]->args[1]->value, 2.0);

  // u^v^w is Pow(u, Pow(v, w)).
  e = parse("u^v^w");
  ASSERT_EQ(e->op, Op::Pow);
  EXPECT_EQ(e->args[0]->var, 0);
  ASSERT_EQ(e->args[1]->op, Op::Pow);
  EXPECT_EQ(e->args[1]->args[0]->var, 1);
  EXPECT_EQ(e->args[1]->args[1]->var, 2);

  // u-v-w is Sub(Sub(u, v), w).
  e = parse("u-v-w");
  ASSERT_EQ(e->op, Op::Sub);
  EXPECT_EQ(e->args[0]->op, Op::Sub);
  EXPECT_EQ(e->args[1]->var, 2);

  // 2^-1 is Pow(2, Neg(1)); unary plus leaves no node.
  e = parse("2^-1");
  ASSERT_EQ(e->op, Op::Pow);
  EXPECT_EQ(e->args[1]->op, Op::Neg);
  EXPECT_EQ(parse("+u")->op, Op::Var);

  // pi is a Number; calls carry their function and arguments.
  e = parse("pi");
  EXPECT_EQ(e->op, Op::Number);
  EXPECT_EQ(e->value, kPi);
  e = parse("max(u, 2)");
  ASSERT_EQ(e->op, Op::Call);
  EXPECT_EQ(e->func, Func::Max);
  ASSERT_EQ(e->args.size(), 2u);
  EXPECT_EQ(e->args[1]->value, 2.0);
}

TEST(ExprParseTest, VariablesMapToIndices) {
  EXPECT_EQ(parse("u")->var, 0);
  EXPECT_EQ(parse("v")->var, 1);
  EXPECT_EQ(parse("w")->var, 2);
  EXPECT_DOUBLE_EQ(value_of("u + 10*v + 100*w", 1, 2, 3), 321.0);
}

TEST(ExprParseTest, LongFlatChainsParseWithoutNestingLimit) {
  // A left-associative chain is a loop, not recursion: 2000 terms are fine.
  std::string text = "u";
  for (int i = 0; i < 2000; ++i) text += "+u";
  const NodePtr e = parse(text);
  EXPECT_DOUBLE_EQ(eval(*e, 0.5, 0, 0), 1000.5);
  EXPECT_EQ(to_string(*derivative(e, 0)), "2001");
  EXPECT_EQ(to_string(*derivative(e, 1)), "0");
}

TEST(ExprBuilderTest, BuildsNodes) {
  const NodePtr one = number(1.0);
  EXPECT_EQ(one->op, Op::Number);
  EXPECT_EQ(one->value, 1.0);
  const NodePtr w = variable(2);
  EXPECT_EQ(w->op, Op::Var);
  EXPECT_EQ(w->var, 2);
  // 1 - u - v built programmatically, as the scene code does for "the remaining weight".
  const NodePtr rest = binary(Op::Sub, binary(Op::Sub, one, variable(0)), variable(1));
  EXPECT_DOUBLE_EQ(eval(*rest, 0.25, 0.5, 0), 0.25);
  EXPECT_EQ(to_string(*rest), "(1-u-v)");
  EXPECT_DOUBLE_EQ(eval(*negate(w), 0, 0, 4), -4.0);
  EXPECT_DOUBLE_EQ(eval(*call(Func::Max, {w, one}), 0, 0, 4), 4.0);
  EXPECT_DOUBLE_EQ(eval(*binary(Op::Pow, w, number(3)), 0, 0, 2), 8.0);
}

TEST(ExprBuilderTest, RejectsInvalidNodes) {
  EXPECT_THROW(number(std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(number(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(number(1e39), std::invalid_argument);
  EXPECT_THROW(variable(3), std::invalid_argument);
  EXPECT_THROW(variable(-1), std::invalid_argument);
  EXPECT_THROW(binary(Op::Neg, number(1), number(2)), std::invalid_argument);
  EXPECT_THROW(binary(Op::Call, number(1), number(2)), std::invalid_argument);
  EXPECT_THROW(binary(Op::Add, nullptr, number(2)), std::invalid_argument);
  EXPECT_THROW(negate(nullptr), std::invalid_argument);
  EXPECT_THROW(call(Func::Sin, {}), std::invalid_argument);
  EXPECT_THROW(call(Func::Min, {number(1)}), std::invalid_argument);
  // A hand-made malformed node is refused by the walkers instead of being read out of bounds.
  Node bad;
  bad.op = Op::Add;
  bad.args = {number(1)};
  EXPECT_THROW(eval(bad, 0, 0, 0), std::invalid_argument);
  EXPECT_THROW(to_string(bad), std::invalid_argument);
  const std::string names[3] = {"u", "v", "w"};
  EXPECT_THROW(to_glsl(bad, names), std::invalid_argument);
}

TEST(ExprBuilderTest, IsConstant) {
  EXPECT_TRUE(is_constant(*parse("1+2*pi")));
  EXPECT_TRUE(is_constant(*parse("sin(2)^max(1,3)")));
  EXPECT_FALSE(is_constant(*parse("u")));
  EXPECT_FALSE(is_constant(*parse("1+2*sin(w)")));
  EXPECT_FALSE(is_constant(*parse("max(1, v)")));
  EXPECT_TRUE(is_constant(*number(4)));
}

TEST(ExprBuilderTest, EqualComparesStructure) {
  EXPECT_TRUE(equal(*parse("u*v+1"), *parse("(u * v) + 1")));
  EXPECT_TRUE(equal(*parse("--u"), *parse("-(-u)")));
  EXPECT_FALSE(equal(*parse("u*v+1"), *parse("u*(v+1)")));
  EXPECT_FALSE(equal(*parse("u"), *parse("v")));
  EXPECT_FALSE(equal(*parse("min(u,v)"), *parse("max(u,v)")));
  EXPECT_FALSE(equal(*parse("2"), *parse("3")));
}

TEST(ExprBuilderTest, FunctionTable) {
  EXPECT_EQ(func_name(Func::Sin), "sin");
  EXPECT_EQ(func_name(Func::Atan), "atan");
  EXPECT_EQ(func_name(Func::Pow), "pow");
  EXPECT_EQ(func_name(Func::Sign), "sign");
  EXPECT_EQ(arity(Func::Log), 1);
  EXPECT_EQ(arity(Func::Min), 2);
  EXPECT_EQ(arity(Func::Max), 2);
  EXPECT_EQ(arity(Func::Pow), 2);
  EXPECT_EQ(arity(Func::Sign), 1);
}

struct TextCase {
  const char* text;
  const char* canonical;
};

class ExprToStringTest : public ::testing::TestWithParam<TextCase> {};

TEST_P(ExprToStringTest, IsCanonicalAndReparsesToTheSameTree) {
  const TextCase& c = GetParam();
  const NodePtr e = parse(c.text);
  const std::string s = to_string(*e);
  EXPECT_EQ(s, c.canonical) << c.text;
  const NodePtr again = parse(s);
  EXPECT_TRUE(equal(*e, *again)) << c.text << " -> " << s;
  EXPECT_EQ(to_string(*again), s);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ExprToStringTest,
    ::testing::Values(
        TextCase{"u*v*(1-w)", "(u*v*(1-w))"}, TextCase{"(1-v)*(1-w)", "((1-v)*(1-w))"},
        TextCase{"(1-u)*v*(1-w)", "((1-u)*v*(1-w))"}, TextCase{"w", "w"},
        TextCase{"u*v-w", "((u*v)-w)"}, TextCase{"1-u-v-w", "(1-u-v-w)"},
        TextCase{"(1-u-v)*(1-w)", "((1-u-v)*(1-w))"}, TextCase{"u-(v-w)", "(u-(v-w))"},
        TextCase{"u/v*w", "(u/v*w)"}, TextCase{"u/(v*w)", "(u/(v*w))"},
        TextCase{"-u^2", "(-(u^2))"}, TextCase{"(-u)^2", "((-u)^2)"},
        TextCase{"2^-1", "(2^(-1))"}, TextCase{"u^v^w", "(u^(v^w))"},
        TextCase{"(u^v)^w", "((u^v)^w)"}, TextCase{"+u", "u"}, TextCase{"--u", "(-(-u))"},
        TextCase{"pi", "3.141592653589793"}, TextCase{".5", "0.5"},
        TextCase{"2.5E+4", "25000"}, TextCase{"1e-3", "0.001"}, TextCase{"1e21", "1e+21"},
        TextCase{"0.1+0.2", "(0.1+0.2)"}, TextCase{"max( u , v )", "max(u,v)"},
        TextCase{"sin(u+v)*cos(w)", "(sin(u+v)*cos(w))"},
        TextCase{"pow(u^2, -v)", "pow(u^2,(-v))"}, TextCase{"sign(u-1)", "sign(u-1)"},
        TextCase{"atan(u)/sqrt(abs(v))", "(atan(u)/sqrt(abs(v)))"}));

TEST(ExprToStringTest, NegativeNumbersAreParenthesisedAndReparseToTheSameValue) {
  const NodePtr e = binary(Op::Pow, number(-2), variable(0));
  EXPECT_EQ(to_string(*e), "((-2)^u)");
  EXPECT_DOUBLE_EQ(eval(*parse(to_string(*e)), 2, 0, 0), 4.0);
  EXPECT_EQ(to_string(*binary(Op::Sub, variable(0), number(-0.5))), "(u-(-0.5))");
}

TEST(ExprToStringTest, NumbersRoundTripExactly) {
  for (double x : {0.1, 1.0 / 3.0, 2.0 / 3.0e-7, 123456789.123456789, 3.4e38, 1e-300,
                   std::numbers::e}) {
    EXPECT_EQ(parse(to_string(*number(x)))->value, x) << to_string(*number(x));
  }
}

}  // namespace
}  // namespace tpps::expr
