// Unit tests of the evaluation tape (values bit-identical to eval, sharing, folding, cost,
// stop) and of GLSL groups (shared subexpressions as locals, text unchanged without them).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "renderer/expr/expr.h"
#include "renderer/expr/tape.h"

namespace tpps::expr {
namespace {

const std::string kNames[3] = {"p.x", "p.y", "p.z"};

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Every function and operator, singular points (log 0, 1/0, asin 2, pow of a negative base,
// sign of 0) and a weight built from others, as the scene parser builds the omitted one.
std::vector<NodePtr> sample_expressions() {
  std::vector<NodePtr> out;
  for (const char* text :
       {"u", "1-u-v-w", "(1-u)*(1-v)*(1-w)", "u*v-w", "sin(u*pi)*cos(v)/tan(w+0.1)", "asin(2*u-1)+acos(v)+atan(w)",
        "sqrt(u-0.5)+exp(v*3)-log(w)", "abs(u-v)+min(u,w)*max(v,0.25)+sign(u-0.5)", "pow(u-0.5,2.5)+u^v^w",
        "(u-0.5)^3+(v-0.5)^-2", "1/u+1/(v-0.5)", "0*u+0*u+u", "-(-u)", "2*pi/3*w", "sign(0)*u", "u^0+0^0"})
    out.push_back(parse(text));
  out.push_back(binary(Op::Sub, binary(Op::Sub, number(1), out[1]), out[2]));
  return out;
}

TEST(ExprTape, ValuesAreBitIdenticalToEval) {
  const std::vector<NodePtr> exprs = sample_expressions();
  Tape tape;
  std::vector<int> slots;
  for (const NodePtr& e : exprs) slots.push_back(tape.add(e));
  std::vector<double> u, v, w;
  for (double a : {0.0, 0.5, 1.0})  // grid corners and centres (the singular points)
    for (double b : {0.0, 0.5, 1.0})
      for (double c : {0.0, 0.5, 1.0}) u.push_back(a), v.push_back(b), w.push_back(c);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 200; ++i) u.push_back(unit(rng)), v.push_back(unit(rng)), w.push_back(unit(rng));
  std::vector<double> values;
  tape.eval(u.data(), v.data(), w.data(), u.size(), slots, values);
  ASSERT_EQ(values.size(), exprs.size() * u.size());
  for (std::size_t k = 0; k < exprs.size(); ++k)
    for (std::size_t i = 0; i < u.size(); ++i) {
      const double expected = eval(*exprs[k], u[i], v[i], w[i]);
      const double got = values[k * u.size() + i];
      EXPECT_TRUE(same_bits(got, expected) || (std::isnan(got) && std::isnan(expected)))
          << to_string(*exprs[k]) << " at " << u[i] << "," << v[i] << "," << w[i] << ": " << got << " vs " << expected;
    }
}

TEST(ExprTape, SharesEqualSubtreesAndFoldsConstants) {
  // The reported request's weights: u+0*u+0*u+... (4 KB). 0*u is one instruction, every
  // prefix sum another: the tape grows with the distinct operations, not the text.
  const std::string text = "u" + repeat("+0*u", 1000);
  Tape tape;
  const int slot = tape.add(parse(text));
  EXPECT_EQ(tape.size(), 1003u);  // u, 0, 0*u, 1000 sums
  EXPECT_EQ(tape.cost(), 1001);
  Tape constants;
  const int c = constants.add(parse("sin(pi/2)*2+3"));
  EXPECT_TRUE(constants.is_number(c));
  EXPECT_EQ(constants.number(c), std::sin(M_PI / 2) * 2 + 3);
  EXPECT_EQ(constants.cost(), 0);
  EXPECT_FALSE(tape.is_number(slot));
}

TEST(ExprTape, CostWeighsTranscendentalOperations) {
  Tape arithmetic, trig;
  arithmetic.add(parse("u*v+w/2-u"));
  trig.add(parse("sin(u)+pow(v,1.5)"));
  EXPECT_EQ(arithmetic.cost(), 4);
  EXPECT_EQ(trig.cost(), 12 + 12 + 1);
}

TEST(ExprTape, DerivativeDagCompilesOncePerNode) {
  // d/du of a 1000-factor product: its unfolded tree has ~500,000 nodes, its DAG ~4,000.
  const NodePtr d = derivative(parse("u" + repeat("*u", 999)), 0);
  Tape tape;
  tape.add(d);
  EXPECT_LT(tape.size(), 5000u);
}

TEST(ExprTape, StopsWhenCancelledOrPastDeadline) {
  Tape tape;
  const std::vector<int> slots{tape.add(parse("u*v+w"))};
  std::vector<double> x(1000, 0.5), values;
  std::atomic<bool> cancel{true};
  try {
    tape.eval(x.data(), x.data(), x.data(), x.size(), slots, values, gl::StopToken{&cancel, std::nullopt});
    FAIL() << "a cancelled token did not stop the evaluation";
  } catch (const gl::DrawCancelled& e) {
    EXPECT_FALSE(e.deadline());
  }
  try {
    tape.eval(x.data(), x.data(), x.data(), x.size(), slots, values,
              gl::StopToken{nullptr, std::chrono::steady_clock::now() - std::chrono::milliseconds(1)});
    FAIL() << "a passed deadline did not stop the evaluation";
  } catch (const gl::DrawCancelled& e) {
    EXPECT_TRUE(e.deadline());
  }
  cancel = false;
  EXPECT_NO_THROW(tape.eval(x.data(), x.data(), x.data(), x.size(), slots, values, gl::StopToken{&cancel, std::nullopt}));
}

TEST(ExprGlslGroup, WithoutSharingTheTextIsToGlsl) {
  const std::vector<NodePtr> exprs = sample_expressions();
  std::vector<NodePtr> trees(exprs.begin(), exprs.end() - 1);  // no shared nodes among them
  const GlslGroup group = to_glsl_group(trees, kNames, "t");
  EXPECT_TRUE(group.locals.empty());
  ASSERT_EQ(group.expressions.size(), trees.size());
  for (std::size_t i = 0; i < trees.size(); ++i) EXPECT_EQ(group.expressions[i], to_glsl(*trees[i], kNames));
  // Small shared subtrees are repeated, as to_glsl would write them.
  const NodePtr x = parse("u*v");
  const GlslGroup small = to_glsl_group({binary(Op::Add, x, x)}, kNames, "t");
  EXPECT_TRUE(small.locals.empty());
  EXPECT_EQ(small.expressions[0], "((p.x*p.y)+(p.x*p.y))");
}

TEST(ExprGlslGroup, LargeSharedSubtreesBecomeLocals) {
  const NodePtr big = parse("u" + repeat("*v+u", 40));  // 161 nodes
  const NodePtr rest = binary(Op::Sub, number(1), big);  // "1 - the other weight"
  const GlslGroup group = to_glsl_group({big, rest}, kNames, "t");
  ASSERT_EQ(group.locals.size(), 1u);
  const std::string text = to_glsl(*big, kNames);  // "(...)": the local's definition is bare
  EXPECT_EQ(group.locals[0], "float t0 = " + text.substr(1, text.size() - 2) + ";");
  EXPECT_EQ(group.expressions[0], "t0");
  EXPECT_EQ(group.expressions[1], "(1.0-t0)");
}

TEST(ExprGlslGroup, DerivativeOfLongProductStaysLinear) {
  // Without locals d/du of u*u*...*u (2000 factors) is ~16 MB of text (quadratic).
  const NodePtr f = parse("u" + repeat("*u", 1999));
  const GlslGroup group = to_glsl_group({derivative(f, 0)}, kNames, "d");
  std::size_t bytes = group.expressions[0].size();
  for (const std::string& line : group.locals) bytes += line.size();
  EXPECT_LT(bytes, 200000u);
  EXPECT_FALSE(group.locals.empty());
}

TEST(ExprGlslGroup, DeepNestingIsSplitIntoLocals) {
  // d/du of ((u*u+u)*u+u)*u+... nests one level deeper per factor; a parser stack does not
  // take thousands of parentheses.
  const NodePtr f = parse("u" + repeat("*u+u", 800));
  const GlslGroup group = to_glsl_group({derivative(f, 0)}, kNames, "d");
  auto depth = [](const std::string& s) {
    int d = 0, most = 0;
    for (char c : s) most = std::max(most, d += c == '(' ? 1 : c == ')' ? -1 : 0);
    return most;
  };
  int most = depth(group.expressions[0]);
  for (const std::string& line : group.locals) most = std::max(most, depth(line));
  EXPECT_LE(most, 200);
}

TEST(ExprGlslGroup, RejectsNull) {
  EXPECT_THROW(to_glsl_group({nullptr}, kNames, "t"), std::invalid_argument);
}

}  // namespace
}  // namespace tpps::expr
