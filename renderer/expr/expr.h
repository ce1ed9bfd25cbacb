#pragma once
// The weight-expression language: text -> AST -> (GLSL source | double value | derivative).
// User text never reaches the GL driver: only GLSL emitted from the AST does.
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace tpps::expr {

/// Limits that keep hostile input from exhausting the parser or the shader compiler.
inline constexpr std::size_t kMaxExpressionBytes = 4096;
inline constexpr int kMaxNesting = 64;

/// A syntax or limit error; column is 1-based into the expression text.
class ParseError : public std::runtime_error {
 public:
  ParseError(int column, const std::string& message)
      : std::runtime_error("column " + std::to_string(column) + ": " + message), column_(column),
        message_(message) {}
  int column() const { return column_; }
  const std::string& message() const { return message_; }

 private:
  int column_;
  std::string message_;
};

enum class Op { Number, Var, Add, Sub, Mul, Div, Pow, Neg, Call };

/// Built-in functions; arity 1 except Min, Max, Pow (2). Sign (-1, 0 or 1, GLSL sign()) was
/// appended for derivatives of abs/min/max; it is also accepted by parse as `sign(x)` so that
/// to_string of a derivative re-parses.
enum class Func { Sin, Cos, Tan, Asin, Acos, Atan, Sqrt, Exp, Log, Abs, Min, Max, Pow, Sign };

struct Node;
using NodePtr = std::shared_ptr<const Node>;

/// One immutable AST node. Variables: 0 = u, 1 = v, 2 = w. `pi` parses to a Number.
struct Node {
  Op op = Op::Number;
  double value = 0.0;       // Number
  int var = 0;              // Var
  Func func = Func::Sin;    // Call
  std::vector<NodePtr> args;  // operands (binary: 2, Neg: 1, Call: arity)
};

/// Parses `text` (numbers, u v w, pi, + - * / ^, unary minus, parentheses, the functions
/// above). `^` is right-associative and binds tighter than unary minus (-u^2 = -(u^2)).
/// Throws ParseError on syntax errors, unknown names, wrong arity, non-finite numbers,
/// text over kMaxExpressionBytes or nesting deeper than kMaxNesting.
/// Columns count bytes. Nesting counts every recursion of the grammar: each parenthesis
/// pair, call argument list, unary sign and `^` exponent adds one level. A number below
/// double range (1e-400) reads as 0; `sign(x)` is accepted as well as the names above.
NodePtr parse(std::string_view text);

/// Evaluates in double precision with the std:: functions (pow = std::pow, min/max =
/// std::fmin/fmax, sign(0) = 0). Throws std::invalid_argument for a malformed node.
double eval(const Node& node, double u, double v, double w);

/// Emits a GLSL `float` expression. var_names gives the GLSL spelling of u, v, w
/// (e.g. {"p.x","p.y","p.z"}). Integer powers are emitted as products (GLSL pow is
/// undefined for negative bases); numbers as float literals that GLSL accepts.
/// Details: every operation is parenthesised, except the left operand of a same-precedence
/// left-associative chain ("(1.0-p.x-p.y)") and call arguments ("sin(p.x+p.y)"). Literals
/// are the double rounded to float, printed "%.9g" (plus ".0" when needed; negative ones in
/// parentheses). Constant integer exponents n: |n| <= 8 -> products of the base text, or
/// 1.0 / products; larger n, or a base whose text is long -> pow(abs(b), n) (times sign(b)
/// for odd n). Other exponents -> pow(b, e). var_names are inserted verbatim, so each must
/// be a GLSL primary or postfix expression (a name, "p.x", "v[0]").
/// Throws std::invalid_argument for a malformed node (wrong operand count, non-finite number).
std::string to_glsl(const Node& node, const std::string (&var_names)[3]);

/// GLSL for expressions that go into one function body (a solid's weights; their derivatives):
/// a subtree they reach more than once (the same node, as derivatives and "1 - the other
/// weights" share them) whose text would be long, and text nested too deep for a compiler's
/// parser, is computed once into a local `float <prefix><i>`, so the text grows linearly with
/// the expressions' DAG, not with its unfolded tree. Everything else is written exactly as
/// to_glsl writes it: expressions without such sharing or nesting give to_glsl's text and no
/// locals. Throws std::invalid_argument for a null or malformed node.
struct GlslGroup {
  std::vector<std::string> locals;       // "float t0 = ...;", each after those it uses
  std::vector<std::string> expressions;  // per root, in order
};
GlslGroup to_glsl_group(const std::vector<NodePtr>& roots, const std::string (&var_names)[3],
                        const std::string& prefix);

/// Canonical, fully parenthesised text of the expression (for hashing and messages).
/// Same parenthesisation as to_glsl; numbers in shortest round-trip form, so parse(to_string(n))
/// evaluates exactly like n (provided the re-parsed text stays within kMaxNesting).
std::string to_string(const Node& node);

/// d(node)/d(var), simplified (constant folding, x*0, x*1, x+0, ...).
/// d|x| = sign(x)*x'; d min(a,b) = (a'*(1-sign(a-b)) + b'*(1+sign(a-b)))/2 and
/// d max(a,b) = (a'*(1+sign(a-b)) + b'*(1-sign(a-b)))/2 (the mean of both sides where a==b);
/// d sign(x) = 0. Each operand's derivative appears once, so the result grows polynomially.
/// Throws std::invalid_argument if var is not 0, 1 or 2.
NodePtr derivative(const NodePtr& node, int var);

/// Builders used by code that composes expressions (e.g. "1 - the other weights").
/// They build exactly the node asked for (no simplification) and throw std::invalid_argument
/// for a null operand, a non-finite number or one beyond float range, a variable outside
/// 0..2, an op that is not binary (binary) or a wrong argument count (call).
NodePtr number(double value);
NodePtr variable(int var);
NodePtr binary(Op op, NodePtr a, NodePtr b);
NodePtr negate(NodePtr a);
NodePtr call(Func func, std::vector<NodePtr> args);

/// True when the expression does not depend on any variable.
bool is_constant(const Node& node);

/// True when the expression calls abs, min, max or sign on something that depends on a
/// variable: its derivatives jump where that argument crosses zero, so a bound from the
/// symbolic second derivatives holds only between those kinks.
bool has_kinks(const Node& node);

/// Structural equality (same ops, functions, variables and number values).
bool equal(const Node& a, const Node& b);

/// Number of arguments `func` takes (1 or 2).
int arity(Func func);

/// The name of `func` as written in expressions and in GLSL ("sin", "pow", "sign", ...).
std::string_view func_name(Func func);

}  // namespace tpps::expr
