// AST -> GLSL 4.50 float expression. Only this text, never user text, reaches the driver.
#include <cmath>
#include <cstdio>
#include <string>

#include "renderer/expr/expr.h"
#include "renderer/expr/internal.h"

namespace tpps::expr {
namespace {

// Integer exponents up to this magnitude become products of the base.
constexpr double kMaxProductExponent = 8;
// Bases whose GLSL text is longer than this are not repeated; pow(abs(b), n) is used instead,
// which keeps the output linear in size for nested powers such as ((u^8)^8)^8.
constexpr std::size_t kMaxRepeatedBaseBytes = 128;
// Integers up to 2^24 are exact in float, so "n.0" is the exact exponent.
constexpr double kMaxExactInteger = 16777216.0;

bool same_chain(Op parent, Op child) {
  const bool additive = (parent == Op::Add || parent == Op::Sub);
  const bool multiplicative = (parent == Op::Mul || parent == Op::Div);
  return (additive && (child == Op::Add || child == Op::Sub)) ||
         (multiplicative && (child == Op::Mul || child == Op::Div));
}

// A GLSL float literal for the float nearest `value`: "%.9g" of that float, with ".0"
// appended when the text would otherwise be an integer literal; negative values in parentheses.
std::string glsl_float(double value) {
  if (!detail::representable(value)) {
    throw std::invalid_argument("expr: number is not finite or beyond float range");
  }
  const float f = static_cast<float>(value);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(std::fabs(f)));
  std::string text = buf;
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return std::signbit(f) ? "(-" + text + ")" : text;
}

class Emitter {
 public:
  explicit Emitter(const std::string (&names)[3]) : names_(names) {}

  std::string emit(const Node& node, bool bare = false) {
    detail::check_node(node);
    switch (node.op) {
      case Op::Number: return glsl_float(node.value);
      case Op::Var: return names_[node.var];
      case Op::Neg: return "(-" + emit(*node.args[0]) + ")";
      case Op::Pow: return emit_pow(*node.args[0], *node.args[1]);
      case Op::Call: {
        if (node.func == Func::Pow) return emit_pow(*node.args[0], *node.args[1]);
        std::string out(func_name(node.func));
        out += '(';
        for (std::size_t i = 0; i < node.args.size(); ++i) {
          if (i > 0) out += ", ";
          out += emit(*node.args[i], true);  // the call's own parentheses delimit it
        }
        return out + ")";
      }
      default: break;
    }
    static constexpr char kSymbols[] = {'+', '-', '*', '/'};
    const char symbol = kSymbols[static_cast<int>(node.op) - static_cast<int>(Op::Add)];
    std::string out = emit(*node.args[0], same_chain(node.op, node.args[0]->op));
    out += symbol;
    out += emit(*node.args[1]);
    return bare ? out : "(" + out + ")";
  }

 private:
  std::string emit_pow(const Node& base, const Node& exponent) {
    if (is_constant(exponent)) {
      const double n = eval(exponent, 0.0, 0.0, 0.0);
      if (std::isfinite(n) && n == std::nearbyint(n) && std::fabs(n) <= kMaxExactInteger) {
        return emit_integer_pow(base, n);
      }
    }
    return "pow(" + emit(base, true) + ", " + emit(exponent, true) + ")";
  }

  std::string emit_integer_pow(const Node& base, double n) {
    if (n == 0) return "1.0";
    // Emit the base once (emitting it twice per level would be exponential for nested
    // powers); only binary operations differ between the bare and the wrapped form.
    const std::string arg = emit(base, true);
    const bool binary_op = base.op == Op::Add || base.op == Op::Sub || base.op == Op::Mul ||
                           base.op == Op::Div;
    const std::string b = binary_op ? "(" + arg + ")" : arg;
    const double magnitude = std::fabs(n);
    if (magnitude <= kMaxProductExponent && b.size() <= kMaxRepeatedBaseBytes) {
      if (magnitude == 1) return n > 0 ? b : "(1.0/" + b + ")";
      std::string product = b;
      for (int i = 1; i < static_cast<int>(magnitude); ++i) product += "*" + b;
      return n > 0 ? "(" + product + ")" : "(1.0/(" + product + "))";
    }
    // pow(x, y) is undefined for x < 0 in GLSL, so raise |b| and restore the sign for odd n.
    const std::string power = "pow(abs(" + arg + "), " + glsl_float(n) + ")";
    const bool odd = std::fmod(magnitude, 2.0) == 1.0;
    return odd ? "(sign(" + arg + ")*" + power + ")" : power;
  }

  const std::string (&names_)[3];
};

}  // namespace

std::string to_glsl(const Node& node, const std::string (&var_names)[3]) {
  return Emitter(var_names).emit(node);
}

}  // namespace tpps::expr
