// Symbolic differentiation d/du, d/dv or d/dw, simplified as it is built.
#include <string>
#include <unordered_map>

#include "renderer/expr/expr.h"
#include "renderer/expr/internal.h"
#include "renderer/expr/simplify.h"

namespace tpps::expr {
namespace {

using namespace detail;  // s_add, s_mul, ...

NodePtr num(double value) { return number(value); }

class Differentiator {
 public:
  explicit Differentiator(int var) : var_(var) {}

  // Memoised per node, so shared subtrees (as in an earlier derivative) are handled once.
  NodePtr d(const NodePtr& node) {
    if (auto it = memo_.find(node.get()); it != memo_.end()) return it->second;
    NodePtr result = compute(node);
    memo_.emplace(node.get(), result);
    return result;
  }

 private:
  NodePtr compute(const NodePtr& node) {
    check_node(*node);
    const auto& args = node->args;
    switch (node->op) {
      case Op::Number: return num(0);
      case Op::Var: return num(node->var == var_ ? 1 : 0);
      case Op::Add: return s_add(d(args[0]), d(args[1]));
      case Op::Sub: return s_sub(d(args[0]), d(args[1]));
      case Op::Neg: return s_neg(d(args[0]));
      case Op::Mul: return s_add(s_mul(d(args[0]), args[1]), s_mul(args[0], d(args[1])));
      case Op::Div: {
        const NodePtr da = d(args[0]);
        const NodePtr db = d(args[1]);
        if (is_number(db, 0)) return s_div(da, args[1]);
        // (a'b - ab') / b^2
        return s_div(s_sub(s_mul(da, args[1]), s_mul(args[0], db)), s_pow(args[1], num(2)));
      }
      case Op::Pow: return power(node, args[0], args[1]);
      case Op::Call: return function(node);
    }
    throw std::invalid_argument("expr: unknown op value");
  }

  // d(a^b): n*a^(n-1)*a' for constant b, else a^b * (b'*log(a) + b*a'/a).
  NodePtr power(const NodePtr& node, const NodePtr& a, const NodePtr& b) {
    const NodePtr da = d(a);
    if (is_constant(*b)) {
      if (is_number(da, 0)) return num(0);
      const double n = eval(*b, 0.0, 0.0, 0.0);
      const NodePtr coefficient = representable(n) ? num(n) : b;
      const NodePtr lowered = representable(n - 1) ? num(n - 1) : s_sub(b, num(1));
      return s_mul(s_mul(coefficient, s_pow(a, lowered)), da);
    }
    const NodePtr db = d(b);
    return s_mul(node, s_add(s_mul(db, s_call(Func::Log, a)), s_div(s_mul(b, da), a)));
  }

  NodePtr function(const NodePtr& node) {
    const auto& args = node->args;
    if (node->func == Func::Pow) return power(node, args[0], args[1]);
    if (node->func == Func::Min || node->func == Func::Max) return min_max(node);
    const NodePtr& x = args[0];
    const NodePtr dx = d(x);
    if (is_number(dx, 0)) return num(0);
    switch (node->func) {
      case Func::Sin: return s_mul(s_call(Func::Cos, x), dx);
      case Func::Cos: return s_neg(s_mul(s_call(Func::Sin, x), dx));
      case Func::Tan: return s_div(dx, s_pow(s_call(Func::Cos, x), num(2)));
      case Func::Asin: return s_div(dx, s_call(Func::Sqrt, s_sub(num(1), s_pow(x, num(2)))));
      case Func::Acos:
        return s_neg(s_div(dx, s_call(Func::Sqrt, s_sub(num(1), s_pow(x, num(2))))));
      case Func::Atan: return s_div(dx, s_add(num(1), s_pow(x, num(2))));
      case Func::Sqrt: return s_div(dx, s_mul(num(2), node));
      case Func::Exp: return s_mul(node, dx);
      case Func::Log: return s_div(dx, x);
      case Func::Abs: return s_mul(s_call(Func::Sign, x), dx);
      case Func::Sign: return num(0);  // zero wherever it is differentiable
      default: break;
    }
    throw std::invalid_argument("expr: unknown function value");
  }

  // d min(a,b) = (a'(1-s) + b'(1+s))/2 with s = sign(a-b); max swaps the weights. Each of
  // a', b' appears once, so nested min/max stay linear in size.
  NodePtr min_max(const NodePtr& node) {
    const NodePtr& a = node->args[0];
    const NodePtr& b = node->args[1];
    const NodePtr da = d(a);
    const NodePtr db = d(b);
    if (is_number(da, 0) && is_number(db, 0)) return num(0);
    const NodePtr s = s_call(Func::Sign, s_sub(a, b));
    const NodePtr more = s_add(num(1), s);
    const NodePtr less = s_sub(num(1), s);
    const bool is_min = node->func == Func::Min;
    return s_div(s_add(s_mul(da, is_min ? less : more), s_mul(db, is_min ? more : less)), num(2));
  }

  int var_;
  std::unordered_map<const Node*, NodePtr> memo_;
};

}  // namespace

NodePtr derivative(const NodePtr& node, int var) {
  if (!node) throw std::invalid_argument("expr: derivative of a null expression");
  if (var < 0 || var > 2) {
    throw std::invalid_argument("expr: derivative variable " + std::to_string(var) +
                                " is not 0 (u), 1 (v) or 2 (w)");
  }
  return Differentiator(var).d(node);
}

}  // namespace tpps::expr
