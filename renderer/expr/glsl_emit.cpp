// AST -> GLSL 4.50 float expression. Only this text, never user text, reaches the driver.
#include <cmath>
#include <cstdio>
#include <string>
#include <unordered_map>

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

// Appends to one output string (returning strings per node would copy each subtree's text
// once per level above it, which is quadratic for long chains).
using Locals = std::unordered_map<const Node*, std::string>;

class Emitter {
 public:
  /// `locals`: nodes already computed into named locals (written as the name), except `defining`.
  Emitter(const std::string (&names)[3], std::string& out, const Locals* locals = nullptr,
          const Node* defining = nullptr)
      : names_(names), out_(out), locals_(locals), defining_(defining) {}

  void emit(const Node& node, bool bare = false) {
    if (locals_ && &node != defining_) {
      if (auto it = locals_->find(&node); it != locals_->end()) {
        out_ += it->second;
        return;
      }
    }
    detail::check_node(node);
    switch (node.op) {
      case Op::Number: out_ += glsl_float(node.value); return;
      case Op::Var: out_ += names_[node.var]; return;
      case Op::Neg:
        out_ += "(-";
        emit(*node.args[0]);
        out_ += ')';
        return;
      case Op::Pow: emit_pow(*node.args[0], *node.args[1]); return;
      case Op::Call:
        if (node.func == Func::Pow) {
          emit_pow(*node.args[0], *node.args[1]);
          return;
        }
        out_ += func_name(node.func);
        out_ += '(';
        for (std::size_t i = 0; i < node.args.size(); ++i) {
          if (i > 0) out_ += ", ";
          emit(*node.args[i], true);  // the call's own parentheses delimit it
        }
        out_ += ')';
        return;
      default: break;
    }
    static constexpr char kSymbols[] = {'+', '-', '*', '/'};
    if (!bare) out_ += '(';
    emit(*node.args[0], same_chain(node.op, node.args[0]->op));
    out_ += kSymbols[static_cast<int>(node.op) - static_cast<int>(Op::Add)];
    emit(*node.args[1]);
    if (!bare) out_ += ')';
  }

 private:
  void emit_pow(const Node& base, const Node& exponent) {
    if (is_constant(exponent)) {
      const double n = eval(exponent, 0.0, 0.0, 0.0);
      if (std::isfinite(n) && n == std::nearbyint(n) && std::fabs(n) <= kMaxExactInteger) {
        emit_integer_pow(base, n);
        return;
      }
    }
    out_ += "pow(";
    emit(base, true);
    out_ += ", ";
    emit(exponent, true);
    out_ += ')';
  }

  void emit_integer_pow(const Node& base, double n) {
    if (n == 0) {
      out_ += "1.0";
      return;
    }
    // Emit the base once, on its own (emitting it twice per level would be exponential for
    // nested powers); only binary operations differ between the bare and the wrapped form.
    std::string arg;
    Emitter(names_, arg, locals_).emit(base, true);
    const bool binary_op = base.op == Op::Add || base.op == Op::Sub || base.op == Op::Mul ||
                           base.op == Op::Div;
    const std::string b = binary_op ? "(" + arg + ")" : arg;
    const double magnitude = std::fabs(n);
    if (magnitude <= kMaxProductExponent && b.size() <= kMaxRepeatedBaseBytes) {
      if (magnitude == 1) {
        out_ += n > 0 ? b : "(1.0/" + b + ")";
        return;
      }
      out_ += n > 0 ? "(" : "(1.0/(";
      out_ += b;
      for (int i = 1; i < static_cast<int>(magnitude); ++i) {
        out_ += '*';
        out_ += b;
      }
      out_ += n > 0 ? ")" : "))";
      return;
    }
    // pow(x, y) is undefined for x < 0 in GLSL, so raise |b| and restore the sign for odd n.
    const bool odd = std::fmod(magnitude, 2.0) == 1.0;
    if (odd) out_ += "(sign(" + arg + ")*";
    out_ += "pow(abs(" + arg + "), " + glsl_float(n) + ")";
    if (odd) out_ += ')';
  }

  const std::string (&names_)[3];
  std::string& out_;
  const Locals* locals_;
  const Node* defining_;
};

// Shared subtrees at least this many nodes long become locals (shorter ones are repeated: at
// most this many nodes per reference, so the text stays linear in the DAG's size). 24 is the
// smallest that leaves every example's and golden scene's program text as it was.
constexpr int kMinSharedNodes = 24;
// Text nested deeper than this (parentheses and calls) becomes a local: compilers' parsers have
// fixed stacks. Text from parse() nests at most about 2 * kMaxNesting + 2 deep, so it never does.
constexpr int kMaxInlineDepth = 160;

// Which nodes of the roots' DAG become locals, children before parents.
class LocalPlanner {
 public:
  explicit LocalPlanner(const std::vector<NodePtr>& roots) {
    for (const NodePtr& r : roots) count(*r);
    for (const NodePtr& r : roots) plan(*r);
  }
  std::vector<const Node*> order;  // the locals, each after the locals its text uses

 private:
  struct Info {
    int refs = 0;
    bool planned = false, local = false;
    long long size = 1;  // nodes of its text (a local counts 1)
    int depth = 0;       // nesting of its text
  };

  void count(const Node& node) {
    detail::check_node(node);
    if (info_[&node].refs++ > 0) return;
    for (const NodePtr& a : node.args) count(*a);
  }

  // Size and depth of `child` as its parent's text sees it.
  std::pair<long long, int> inline_cost(const Node& child) {
    const Info& c = info_[&child];
    return c.local ? std::pair<long long, int>{1, 0} : std::pair<long long, int>{c.size, c.depth};
  }

  void plan(const Node& node) {
    Info& self = info_[&node];
    if (self.planned) return;
    self.planned = true;
    for (const NodePtr& a : node.args) plan(*a);
    long long size = 1;
    int depth = 0;
    for (std::size_t i = 0; i < node.args.size(); ++i) {
      const auto [s, d] = inline_cost(*node.args[i]);
      size += s;
      const bool chain = i == 0 && node.args.size() == 2 && node.op != Op::Call && same_chain(node.op, node.args[0]->op);
      depth = std::max(depth, d + (chain ? 0 : 1));
    }
    self.size = size;  // (references into an unordered_map stay valid)
    self.depth = depth;
    const bool leaf = node.args.empty();
    self.local = !leaf && ((self.refs >= 2 && size >= kMinSharedNodes) || depth >= kMaxInlineDepth);
    if (self.local) order.push_back(&node);
  }

  std::unordered_map<const Node*, Info> info_;
};

}  // namespace

std::string to_glsl(const Node& node, const std::string (&var_names)[3]) {
  std::string out;
  Emitter(var_names, out).emit(node);
  return out;
}

GlslGroup to_glsl_group(const std::vector<NodePtr>& roots, const std::string (&var_names)[3],
                        const std::string& prefix) {
  for (const NodePtr& r : roots)
    if (!r) throw std::invalid_argument("expr: null expression");
  const LocalPlanner planner(roots);
  GlslGroup group;
  Locals locals;
  for (const Node* node : planner.order) {
    const std::string name = prefix + std::to_string(locals.size());
    std::string line = "float " + name + " = ";
    Emitter(var_names, line, &locals, node).emit(*node, true);
    group.locals.push_back(line + ";");
    locals.emplace(node, name);
  }
  for (const NodePtr& r : roots) {
    std::string out;
    Emitter(var_names, out, &locals).emit(*r);
    group.expressions.push_back(std::move(out));
  }
  return group;
}

}  // namespace tpps::expr
