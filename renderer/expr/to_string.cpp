// Canonical text of an AST: every operation parenthesised, numbers in shortest round-trip form.
#include <charconv>
#include <cmath>

#include "renderer/expr/expr.h"
#include "renderer/expr/internal.h"

namespace tpps::expr {
namespace {

// Same precedence level and left-associative: the left operand needs no extra parentheses.
bool same_chain(Op parent, Op child) {
  const bool additive = (parent == Op::Add || parent == Op::Sub);
  const bool multiplicative = (parent == Op::Mul || parent == Op::Div);
  return (additive && (child == Op::Add || child == Op::Sub)) ||
         (multiplicative && (child == Op::Mul || child == Op::Div));
}

void append_number(std::string& out, double value) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, std::fabs(value));
  const std::string_view digits(buf, ec == std::errc() ? static_cast<std::size_t>(end - buf) : 0);
  if (std::signbit(value) && !std::isnan(value)) {
    out += "(-";
    out += digits;
    out += ')';
  } else {
    out += digits;
  }
}

void append(std::string& out, const Node& node, bool bare) {
  detail::check_node(node);
  switch (node.op) {
    case Op::Number: append_number(out, node.value); return;
    case Op::Var: out += static_cast<char>('u' + node.var); return;
    case Op::Neg:
      out += "(-";
      append(out, *node.args[0], false);
      out += ')';
      return;
    case Op::Call:
      out += func_name(node.func);
      out += '(';
      for (std::size_t i = 0; i < node.args.size(); ++i) {
        if (i > 0) out += ',';
        append(out, *node.args[i], true);  // the call's own parentheses delimit it
      }
      out += ')';
      return;
    default: break;
  }
  static constexpr char kSymbols[] = {'+', '-', '*', '/', '^'};
  const char symbol = kSymbols[static_cast<int>(node.op) - static_cast<int>(Op::Add)];
  if (!bare) out += '(';
  append(out, *node.args[0], same_chain(node.op, node.args[0]->op));
  out += symbol;
  append(out, *node.args[1], false);
  if (!bare) out += ')';
}

}  // namespace

std::string to_string(const Node& node) {
  std::string out;
  append(out, node, false);
  return out;
}

}  // namespace tpps::expr
