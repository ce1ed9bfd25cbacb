#pragma once
// Simplifying node constructors used by derivative(); internal to the expr module.
// Each folds numbers (when the result has a float literal) and applies local identities such
// as 0*x = 0, 1*x = x, x+0 = x, 0-x = -x, --x = x, x^1 = x, x^0 = 1.
#include "renderer/expr/expr.h"

namespace tpps::expr::detail {

/// True when `node` is the Number `value`.
bool is_number(const NodePtr& node, double value);

NodePtr s_add(NodePtr a, NodePtr b);
NodePtr s_sub(NodePtr a, NodePtr b);
NodePtr s_mul(NodePtr a, NodePtr b);
NodePtr s_div(NodePtr a, NodePtr b);
NodePtr s_pow(NodePtr a, NodePtr b);
NodePtr s_neg(NodePtr a);
/// A call of a one-argument function, folded when its argument is a number.
NodePtr s_call(Func func, NodePtr a);

}  // namespace tpps::expr::detail
