#pragma once
// Helpers shared by the expr module's source files; not part of the public API.
#include <optional>
#include <string_view>

#include "renderer/expr/expr.h"

namespace tpps::expr::detail {

/// Largest finite float (FLT_MAX); numbers beyond it have no GLSL float literal.
inline constexpr double kMaxFloat = 3.4028234663852886e38;

/// The function called `name`, if there is one.
std::optional<Func> find_func(std::string_view name);

/// Applies `func` in double precision (std:: functions; sign(0) = 0). `b` is ignored for
/// functions of one argument.
double apply_func(Func func, double a, double b);

/// Applies a binary Op (Add, Sub, Mul, Div, Pow) in double precision.
double apply_binary(Op op, double a, double b);

/// Throws std::invalid_argument unless `node` has the operand count its op needs, non-null
/// operands and (for Var) an index in 0..2. Does not recurse.
void check_node(const Node& node);

/// True for a number that has a GLSL float literal: finite and |value| <= kMaxFloat.
bool representable(double value);

}  // namespace tpps::expr::detail
