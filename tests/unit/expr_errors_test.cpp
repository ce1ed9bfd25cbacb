// Unit tests of parse errors: every message and column, the limits, and hostile input.
#include <gtest/gtest.h>

#include <string>

#include "renderer/expr/expr.h"

namespace tpps::expr {
namespace {

struct ErrorCase {
  std::string text;
  int column;
  std::string message;
};

void PrintTo(const ErrorCase& c, std::ostream* os) { *os << "\"" << c.text << "\""; }

class ExprErrorTest : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(ExprErrorTest, ReportsMessageAndColumn) {
  const ErrorCase& c = GetParam();
  try {
    parse(c.text);
    FAIL() << "parsed without error: " << c.text;
  } catch (const ParseError& e) {
    EXPECT_EQ(e.message(), c.message) << c.text;
    EXPECT_EQ(e.column(), c.column) << c.text;
  }
}

const std::string kRange = " is out of range (float allows magnitudes up to 3.4e38)";

INSTANTIATE_TEST_SUITE_P(
    Lexical, ExprErrorTest,
    ::testing::Values(
        ErrorCase{"u#v", 2, "unexpected character '#'"},
        ErrorCase{"u + $", 5, "unexpected character '$'"},
        ErrorCase{"u;", 2, "unexpected character ';'"},
        ErrorCase{"u.v", 2, "unexpected character '.'"},
        ErrorCase{".", 1, "unexpected character '.'"},
        ErrorCase{"u\x01", 2, "unexpected byte 0x01"},
        ErrorCase{std::string("u+\0", 3), 3, "unexpected byte 0x00"},
        ErrorCase{"\xC3\xA9", 1, "unexpected byte 0xC3"},
        ErrorCase{"u\v", 2, "unexpected byte 0x0B"},
        ErrorCase{"1e", 1, "malformed number '1e': the exponent needs digits"},
        ErrorCase{"u*2.5e+", 3, "malformed number '2.5e+': the exponent needs digits"},
        ErrorCase{"1E-x", 1, "malformed number '1E-': the exponent needs digits"},
        ErrorCase{"1e39", 1, "number '1e39'" + kRange},
        ErrorCase{"u+1e999", 3, "number '1e999'" + kRange},
        ErrorCase{"3.5e38", 1, "number '3.5e38'" + kRange},
        ErrorCase{"-340282350000000000000000000000000000000", 2,
                  "number '34028235000000000000000000000000...'" + kRange}));

INSTANTIATE_TEST_SUITE_P(
    Syntax, ExprErrorTest,
    ::testing::Values(
        ErrorCase{"", 1, "empty expression"}, ErrorCase{"   ", 1, "empty expression"},
        ErrorCase{"u+", 3, "unexpected end of expression"},
        ErrorCase{"u +   ", 7, "unexpected end of expression"},
        ErrorCase{"u^", 3, "unexpected end of expression"},
        ErrorCase{"-", 2, "unexpected end of expression"},
        ErrorCase{"*u", 1, "unexpected '*'"}, ErrorCase{"u*)", 3, "unexpected ')'"},
        ErrorCase{"()", 2, "unexpected ')'"}, ErrorCase{"u+*v", 3, "unexpected '*'"},
        ErrorCase{"max(u,)", 7, "unexpected ')'"}, ErrorCase{"max(,u)", 5, "unexpected ','"},
        ErrorCase{"u^^2", 3, "unexpected '^'"},
        ErrorCase{"(u+v", 5, "missing ')'"}, ErrorCase{"((u)", 5, "missing ')'"},
        ErrorCase{"(u v)", 4, "missing ')' before 'v'"},
        ErrorCase{"max(u v)", 7, "missing ')' before 'v'"},
        ErrorCase{"sin(u", 6, "missing ')'"},
        ErrorCase{"u v", 3, "unexpected 'v' after end of expression"},
        ErrorCase{"2u", 2, "unexpected 'u' after end of expression"},
        ErrorCase{"u(2)", 2, "unexpected '(' after end of expression"},
        ErrorCase{"1.2.3", 4, "unexpected '.3' after end of expression"},
        ErrorCase{"u,v", 2, "unexpected ',' after end of expression"},
        ErrorCase{"u)", 2, "unmatched ')'"}, ErrorCase{"(u))", 4, "unmatched ')'"},
        ErrorCase{"sin u", 5, "expected '(' after 'sin', found 'u'"},
        ErrorCase{"1+sqrt", 7, "expected '(' after 'sqrt', found end of expression"}));

INSTANTIATE_TEST_SUITE_P(
    Names, ExprErrorTest,
    ::testing::Values(
        ErrorCase{"sn(u)", 1, "unknown name 'sn'; did you mean 'sin'?"},
        ErrorCase{"u+sn", 3, "unknown name 'sn'; did you mean 'sin'?"},
        ErrorCase{"sqr(u)", 1, "unknown name 'sqr'; did you mean 'sqrt'?"},
        ErrorCase{"2*coss(u)", 3, "unknown name 'coss'; did you mean 'cos'?"},
        ErrorCase{"SIN(u)", 1, "unknown name 'SIN'; did you mean 'sin'?"},
        ErrorCase{"Pi", 1, "unknown name 'Pi'; did you mean 'pi'?"},
        ErrorCase{"x*2", 1, "unknown name 'x'; did you mean 'u'?"},
        ErrorCase{"2*y", 3, "unknown name 'y'; did you mean 'v'?"},
        ErrorCase{"z", 1, "unknown name 'z'; did you mean 'w'?"},
        ErrorCase{"U", 1, "unknown name 'U'; did you mean 'u'?"},
        ErrorCase{"foo", 1, "unknown name 'foo'"},
        ErrorCase{"u + hello(v)", 5, "unknown name 'hello'"},
        ErrorCase{"e", 1, "unknown name 'e'; did you mean 'exp(1)'?"},
        ErrorCase{"q", 1, "unknown name 'q'"},
        ErrorCase{"u2", 1, "unknown name 'u2'; did you mean 'u'?"},
        ErrorCase{"x(u)", 1, "unknown name 'x'"}));

INSTANTIATE_TEST_SUITE_P(
    Arity, ExprErrorTest,
    ::testing::Values(ErrorCase{"max(u)", 1, "max expects 2 arguments, got 1"},
                      ErrorCase{"u*min(u,v,w)", 3, "min expects 2 arguments, got 3"},
                      ErrorCase{"u*pow()", 3, "pow expects 2 arguments, got 0"},
                      ErrorCase{"sin(u,v)", 1, "sin expects 1 argument, got 2"},
                      ErrorCase{"1+log()", 3, "log expects 1 argument, got 0"},
                      ErrorCase{"sign(u, v)", 1, "sign expects 1 argument, got 2"}));

const std::string kTooDeep = "expression nests deeper than 64 levels";

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

INSTANTIATE_TEST_SUITE_P(
    Nesting, ExprErrorTest,
    ::testing::Values(ErrorCase{repeat("(", 65) + "u" + repeat(")", 65), 65, kTooDeep},
                      ErrorCase{repeat("-", 65) + "u", 65, kTooDeep},
                      ErrorCase{repeat("+", 65) + "u", 65, kTooDeep},
                      ErrorCase{"u" + repeat("^u", 65), 130, kTooDeep},
                      ErrorCase{repeat("sin(", 65) + "u" + repeat(")", 65), 260, kTooDeep},
                      ErrorCase{repeat("-(", 33) + "u" + repeat(")", 33), 65, kTooDeep},
                      ErrorCase{"2^" + repeat("-2^", 64) + "2", 98, kTooDeep},
                      ErrorCase{repeat("(", 4096), 65, kTooDeep},
                      ErrorCase{repeat("-", 4096), 65, kTooDeep}));

INSTANTIATE_TEST_SUITE_P(
    Length, ExprErrorTest,
    ::testing::Values(ErrorCase{std::string(4097, '1'), 4097,
                                "expression is longer than 4096 bytes"},
                      ErrorCase{"u" + std::string(4096, ' '), 4097,
                                "expression is longer than 4096 bytes"},
                      ErrorCase{std::string(100000, '('), 4097,
                                "expression is longer than 4096 bytes"},
                      ErrorCase{std::string(100000, '-'), 4097,
                                "expression is longer than 4096 bytes"}));

TEST(ExprLimitsTest, AcceptsInputsExactlyAtTheLimits) {
  EXPECT_DOUBLE_EQ(eval(*parse(repeat("(", 64) + "u" + repeat(")", 64)), 2, 0, 0), 2.0);
  EXPECT_DOUBLE_EQ(eval(*parse(repeat("-", 64) + "u"), 2, 0, 0), 2.0);
  EXPECT_DOUBLE_EQ(eval(*parse(repeat("sin(", 64) + "0" + repeat(")", 64)), 0, 0, 0), 0.0);
  EXPECT_DOUBLE_EQ(eval(*parse("1" + repeat("^1", 64)), 0, 0, 0), 1.0);
  const std::string exactly = "u" + std::string(kMaxExpressionBytes - 1, ' ');
  ASSERT_EQ(exactly.size(), kMaxExpressionBytes);
  EXPECT_DOUBLE_EQ(eval(*parse(exactly), 5, 0, 0), 5.0);
}

TEST(ExprLimitsTest, NestingIsCountedAcrossSiblingsNotAccumulated) {
  // 64 levels in each of many siblings is fine: depth is restored after each closes.
  const std::string deep = repeat("(", 64) + "u" + repeat(")", 64);
  std::string text = deep;
  for (int i = 0; i < 10; ++i) text += "+" + deep;
  EXPECT_DOUBLE_EQ(eval(*parse(text), 1, 0, 0), 11.0);
}

TEST(ExprLimitsTest, ErrorIsARuntimeErrorWithColumnInWhat) {
  try {
    parse("u+");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "column 3: unexpected end of expression");
  }
}

TEST(ExprLimitsTest, FirstErrorInSourceOrderWins) {
  // The syntax error at column 3 comes before the bad character at column 5.
  try {
    parse("u+*v#");
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.column(), 3);
  }
}

TEST(ExprLimitsTest, HostileInputsThrowInsteadOfCrashing) {
  // A range of hostile shapes at and beyond every limit: each must throw ParseError.
  const std::vector<std::string> hostile = {
      repeat("(", 5000),          repeat("-", 4000) + "u",  repeat("u^", 2000) + "u",
      repeat("sin(", 1000),       repeat("max(u,", 800),   repeat("(-", 2000),
      repeat("pow(u,", 600) + "u", repeat("2^-", 1300) + "2", std::string(4000, '9') + "e9",
  };
  for (const std::string& text : hostile) {
    EXPECT_THROW(parse(text), ParseError) << text.substr(0, 20);
  }
}

}  // namespace
}  // namespace tpps::expr
