// Local algebraic simplification while building nodes (see simplify.h).
#include "renderer/expr/simplify.h"

#include "renderer/expr/internal.h"

namespace tpps::expr::detail {
namespace {

bool is_num(const NodePtr& n) { return n->op == Op::Number; }
bool is_neg(const NodePtr& n) { return n->op == Op::Neg; }

// The folded value of `op` on two numbers, if it has a float literal.
NodePtr fold(Op op, const NodePtr& a, const NodePtr& b) {
  if (!is_num(a) || !is_num(b)) return nullptr;
  const double r = apply_binary(op, a->value, b->value);
  return representable(r) ? number(r == 0 ? 0.0 : r) : nullptr;  // no -0 in the output
}

}  // namespace

bool is_number(const NodePtr& node, double value) {
  return node->op == Op::Number && node->value == value;
}

NodePtr s_add(NodePtr a, NodePtr b) {
  if (NodePtr f = fold(Op::Add, a, b)) return f;
  if (is_number(a, 0)) return b;
  if (is_number(b, 0)) return a;
  if (is_neg(b)) return s_sub(a, b->args[0]);                       // a + -b = a - b
  if (is_neg(a)) return s_sub(b, a->args[0]);                       // -a + b = b - a
  if (is_num(b) && b->value < 0) return s_sub(a, number(-b->value));  // a + (-2) = a - 2
  return binary(Op::Add, std::move(a), std::move(b));
}

NodePtr s_sub(NodePtr a, NodePtr b) {
  if (NodePtr f = fold(Op::Sub, a, b)) return f;
  if (a == b) return number(0);  // the very same subtree
  if (is_number(b, 0)) return a;
  if (is_number(a, 0)) return s_neg(b);
  if (is_neg(b)) return s_add(a, b->args[0]);                       // a - -b = a + b
  if (is_num(b) && b->value < 0) return s_add(a, number(-b->value));  // a - (-2) = a + 2
  return binary(Op::Sub, std::move(a), std::move(b));
}

NodePtr s_mul(NodePtr a, NodePtr b) {
  if (NodePtr f = fold(Op::Mul, a, b)) return f;
  if (is_number(a, 0) || is_number(b, 0)) return number(0);
  if (is_number(a, 1)) return b;
  if (is_number(b, 1)) return a;
  if (is_number(a, -1)) return s_neg(b);
  if (is_number(b, -1)) return s_neg(a);
  if (is_neg(a)) return s_neg(s_mul(a->args[0], b));  // (-a)*b = -(a*b)
  if (is_neg(b)) return s_neg(s_mul(a, b->args[0]));  // a*(-b) = -(a*b)
  if (is_num(b)) return s_mul(b, a);                  // numbers first: x*2 = 2*x
  if (is_num(a) && b->op == Op::Mul && is_num(b->args[0])) {
    if (NodePtr f = fold(Op::Mul, a, b->args[0])) return s_mul(f, b->args[1]);  // 2*(3*x) = 6*x
  }
  return binary(Op::Mul, std::move(a), std::move(b));
}

NodePtr s_div(NodePtr a, NodePtr b) {
  if (NodePtr f = fold(Op::Div, a, b)) return f;
  if (is_number(a, 0) && !is_number(b, 0)) return a;
  if (is_number(b, 1)) return a;
  if (is_number(b, -1)) return s_neg(a);
  if (is_neg(a)) return s_neg(s_div(a->args[0], b));  // (-a)/b = -(a/b)
  if (is_neg(b)) return s_neg(s_div(a, b->args[0]));  // a/(-b) = -(a/b)
  return binary(Op::Div, std::move(a), std::move(b));
}

NodePtr s_pow(NodePtr a, NodePtr b) {
  if (NodePtr f = fold(Op::Pow, a, b)) return f;
  if (is_number(b, 0) || is_number(a, 1)) return number(1);
  if (is_number(b, 1)) return a;
  return binary(Op::Pow, std::move(a), std::move(b));
}

NodePtr s_neg(NodePtr a) {
  if (is_num(a)) return number(a->value == 0 ? 0.0 : -a->value);
  if (is_neg(a)) return a->args[0];                                 // --x = x
  if (a->op == Op::Sub) return s_sub(a->args[1], a->args[0]);       // -(x-y) = y-x
  if (a->op == Op::Mul && is_num(a->args[0])) {                     // -(2*x) = (-2)*x
    return s_mul(number(-a->args[0]->value), a->args[1]);
  }
  return negate(std::move(a));
}

NodePtr s_call(Func func, NodePtr a) {
  if (is_num(a)) {
    const double r = apply_func(func, a->value, 0.0);
    if (representable(r)) return number(r == 0 ? 0.0 : r);
  }
  return call(func, {std::move(a)});
}

}  // namespace tpps::expr::detail
