// Node construction, validation and the structural queries (is_constant, equal).
#include <cmath>
#include <string>

#include "renderer/expr/internal.h"

namespace tpps::expr {
namespace {

std::size_t expected_operands(const Node& node) {
  switch (node.op) {
    case Op::Number:
    case Op::Var: return 0;
    case Op::Neg: return 1;
    case Op::Add:
    case Op::Sub:
    case Op::Mul:
    case Op::Div:
    case Op::Pow: return 2;
    case Op::Call: return static_cast<std::size_t>(arity(node.func));
  }
  throw std::invalid_argument("expr: unknown op value");
}

NodePtr make(Node node) {
  detail::check_node(node);
  return std::make_shared<const Node>(std::move(node));
}

}  // namespace

namespace detail {

void check_node(const Node& node) {
  if (node.args.size() != expected_operands(node)) {
    throw std::invalid_argument("expr: node has " + std::to_string(node.args.size()) +
                                " operands, expected " + std::to_string(expected_operands(node)));
  }
  for (const NodePtr& arg : node.args) {
    if (!arg) throw std::invalid_argument("expr: null operand");
  }
  if (node.op == Op::Var && (node.var < 0 || node.var > 2)) {
    throw std::invalid_argument("expr: variable index " + std::to_string(node.var) +
                                " is not 0 (u), 1 (v) or 2 (w)");
  }
}

}  // namespace detail

NodePtr number(double value) {
  if (!detail::representable(value)) {
    throw std::invalid_argument("expr: number " + std::to_string(value) +
                                " is not finite or beyond float range");
  }
  Node n;
  n.op = Op::Number;
  n.value = value;
  return make(std::move(n));
}

NodePtr variable(int var) {
  Node n;
  n.op = Op::Var;
  n.var = var;
  return make(std::move(n));
}

NodePtr binary(Op op, NodePtr a, NodePtr b) {
  if (op != Op::Add && op != Op::Sub && op != Op::Mul && op != Op::Div && op != Op::Pow) {
    throw std::invalid_argument("expr: binary() needs Add, Sub, Mul, Div or Pow");
  }
  Node n;
  n.op = op;
  n.args = {std::move(a), std::move(b)};
  return make(std::move(n));
}

NodePtr negate(NodePtr a) {
  Node n;
  n.op = Op::Neg;
  n.args = {std::move(a)};
  return make(std::move(n));
}

NodePtr call(Func func, std::vector<NodePtr> args) {
  Node n;
  n.op = Op::Call;
  n.func = func;
  n.args = std::move(args);
  return make(std::move(n));
}

bool is_constant(const Node& node) {
  if (node.op == Op::Var) return false;
  for (const NodePtr& arg : node.args) {
    if (arg && !is_constant(*arg)) return false;
  }
  return true;
}

bool has_kinks(const Node& node) {
  if (node.op == Op::Call &&
      (node.func == Func::Abs || node.func == Func::Min || node.func == Func::Max || node.func == Func::Sign) &&
      !is_constant(node))
    return true;
  for (const NodePtr& arg : node.args)
    if (arg && has_kinks(*arg)) return true;
  return false;
}

bool equal(const Node& a, const Node& b) {
  if (&a == &b) return true;
  if (a.op != b.op || a.args.size() != b.args.size()) return false;
  switch (a.op) {
    case Op::Number:
      if (!(a.value == b.value || (std::isnan(a.value) && std::isnan(b.value)))) return false;
      break;
    case Op::Var:
      if (a.var != b.var) return false;
      break;
    case Op::Call:
      if (a.func != b.func) return false;
      break;
    default: break;
  }
  for (std::size_t i = 0; i < a.args.size(); ++i) {
    const NodePtr& x = a.args[i];
    const NodePtr& y = b.args[i];
    if (!x || !y) {
      if (x != y) return false;
    } else if (!equal(*x, *y)) {
      return false;
    }
  }
  return true;
}

}  // namespace tpps::expr
