// Double-precision evaluation of an AST at one (u, v, w).
#include "renderer/expr/expr.h"
#include "renderer/expr/internal.h"

namespace tpps::expr {

double eval(const Node& node, double u, double v, double w) {
  detail::check_node(node);
  switch (node.op) {
    case Op::Number: return node.value;
    case Op::Var: return node.var == 0 ? u : (node.var == 1 ? v : w);
    case Op::Neg: return -eval(*node.args[0], u, v, w);
    case Op::Add:
    case Op::Sub:
    case Op::Mul:
    case Op::Div:
    case Op::Pow:
      return detail::apply_binary(node.op, eval(*node.args[0], u, v, w),
                                  eval(*node.args[1], u, v, w));
    case Op::Call: {
      const double a = eval(*node.args[0], u, v, w);
      const double b = node.args.size() > 1 ? eval(*node.args[1], u, v, w) : 0.0;
      return detail::apply_func(node.func, a, b);
    }
  }
  throw std::invalid_argument("expr: unknown op value");
}

}  // namespace tpps::expr
