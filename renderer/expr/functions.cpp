// The table of built-in functions: names, arities and their double-precision meaning.
#include <array>
#include <cmath>

#include "renderer/expr/internal.h"

namespace tpps::expr {
namespace {

struct FuncInfo {
  Func func;
  std::string_view name;
  int arity;
};

constexpr std::array<FuncInfo, 14> kFuncs{{
    {Func::Sin, "sin", 1},   {Func::Cos, "cos", 1},   {Func::Tan, "tan", 1},
    {Func::Asin, "asin", 1}, {Func::Acos, "acos", 1}, {Func::Atan, "atan", 1},
    {Func::Sqrt, "sqrt", 1}, {Func::Exp, "exp", 1},   {Func::Log, "log", 1},
    {Func::Abs, "abs", 1},   {Func::Min, "min", 2},   {Func::Max, "max", 2},
    {Func::Pow, "pow", 2},   {Func::Sign, "sign", 1},
}};

const FuncInfo& info(Func func) {
  const auto index = static_cast<std::size_t>(func);
  if (index >= kFuncs.size() || kFuncs[index].func != func) {
    throw std::invalid_argument("expr: unknown function value");
  }
  return kFuncs[index];
}

}  // namespace

int arity(Func func) { return info(func).arity; }

std::string_view func_name(Func func) { return info(func).name; }

namespace detail {

std::optional<Func> find_func(std::string_view name) {
  for (const FuncInfo& f : kFuncs) {
    if (f.name == name) return f.func;
  }
  return std::nullopt;
}

double apply_func(Func func, double a, double b) {
  switch (func) {
    case Func::Sin: return std::sin(a);
    case Func::Cos: return std::cos(a);
    case Func::Tan: return std::tan(a);
    case Func::Asin: return std::asin(a);
    case Func::Acos: return std::acos(a);
    case Func::Atan: return std::atan(a);
    case Func::Sqrt: return std::sqrt(a);
    case Func::Exp: return std::exp(a);
    case Func::Log: return std::log(a);
    case Func::Abs: return std::fabs(a);
    case Func::Min: return std::fmin(a, b);
    case Func::Max: return std::fmax(a, b);
    case Func::Pow: return std::pow(a, b);
    case Func::Sign: return a > 0.0 ? 1.0 : (a < 0.0 ? -1.0 : a);  // keeps 0, -0 and NaN
  }
  throw std::invalid_argument("expr: unknown function value");
}

double apply_binary(Op op, double a, double b) {
  switch (op) {
    case Op::Add: return a + b;
    case Op::Sub: return a - b;
    case Op::Mul: return a * b;
    case Op::Div: return a / b;
    case Op::Pow: return std::pow(a, b);
    default: throw std::invalid_argument("expr: not a binary operation");
  }
}

bool representable(double value) { return std::isfinite(value) && std::fabs(value) <= kMaxFloat; }

}  // namespace detail
}  // namespace tpps::expr
