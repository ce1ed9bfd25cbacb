// Recursive-descent parser: expression text -> AST, with limits on length and nesting.
//
//   expr    := term (('+' | '-') term)*
//   term    := unary (('*' | '/') unary)*
//   unary   := ('-' | '+') unary | power
//   power   := primary ('^' unary)?            (right-associative; 2^-1 is allowed)
//   primary := number | 'u' | 'v' | 'w' | 'pi' | name '(' [expr (',' expr)*] ')' | '(' expr ')'
#include <numbers>
#include <string>

#include "renderer/expr/expr.h"
#include "renderer/expr/internal.h"
#include "renderer/expr/lexer.h"
#include "renderer/expr/suggest.h"

namespace tpps::expr {
namespace {

using detail::Token;
using detail::TokenKind;

class Parser {
 public:
  explicit Parser(std::string_view text) : lexer_(text) { advance(); }

  NodePtr parse_all() {
    if (tok_.kind == TokenKind::End) throw ParseError(1, "empty expression");
    NodePtr result = parse_expr();
    if (tok_.kind == TokenKind::RParen) throw ParseError(tok_.column, "unmatched ')'");
    if (tok_.kind != TokenKind::End) {
      throw ParseError(tok_.column,
                       "unexpected " + detail::describe(tok_) + " after end of expression");
    }
    return result;
  }

 private:
  // One level of recursion; throws before the level beyond kMaxNesting is entered.
  class Nest {
   public:
    Nest(Parser& p, int column) : p_(p) {
      if (p_.depth_ >= kMaxNesting) {
        throw ParseError(column, "expression nests deeper than " + std::to_string(kMaxNesting) +
                                     " levels");
      }
      ++p_.depth_;
    }
    ~Nest() { --p_.depth_; }
    Nest(const Nest&) = delete;
    Nest& operator=(const Nest&) = delete;

   private:
    Parser& p_;
  };

  void advance() { tok_ = lexer_.next(); }

  static NodePtr make(Op op, std::vector<NodePtr> args) {
    Node n;
    n.op = op;
    n.args = std::move(args);
    return std::make_shared<const Node>(std::move(n));
  }

  NodePtr parse_expr() {
    NodePtr lhs = parse_term();
    while (tok_.kind == TokenKind::Plus || tok_.kind == TokenKind::Minus) {
      const Op op = tok_.kind == TokenKind::Plus ? Op::Add : Op::Sub;
      advance();
      lhs = make(op, {lhs, parse_term()});
    }
    return lhs;
  }

  NodePtr parse_term() {
    NodePtr lhs = parse_unary();
    while (tok_.kind == TokenKind::Star || tok_.kind == TokenKind::Slash) {
      const Op op = tok_.kind == TokenKind::Star ? Op::Mul : Op::Div;
      advance();
      lhs = make(op, {lhs, parse_unary()});
    }
    return lhs;
  }

  NodePtr parse_unary() {
    if (tok_.kind == TokenKind::Minus || tok_.kind == TokenKind::Plus) {
      const bool minus = tok_.kind == TokenKind::Minus;
      Nest nest(*this, tok_.column);
      advance();
      NodePtr operand = parse_unary();
      return minus ? make(Op::Neg, {operand}) : operand;
    }
    return parse_power();
  }

  NodePtr parse_power() {
    NodePtr base = parse_primary();
    if (tok_.kind != TokenKind::Caret) return base;
    Nest nest(*this, tok_.column);
    advance();
    return make(Op::Pow, {base, parse_unary()});
  }

  NodePtr parse_primary() {
    switch (tok_.kind) {
      case TokenKind::Number: {
        Node n;
        n.op = Op::Number;
        n.value = tok_.value;
        advance();
        return std::make_shared<const Node>(std::move(n));
      }
      case TokenKind::Ident: return parse_name();
      case TokenKind::LParen: {
        Nest nest(*this, tok_.column);
        advance();
        NodePtr inner = parse_expr();
        expect_close();
        return inner;
      }
      case TokenKind::End: throw ParseError(tok_.column, "unexpected end of expression");
      default: throw ParseError(tok_.column, "unexpected " + detail::describe(tok_));
    }
  }

  void expect_close() {
    if (tok_.kind == TokenKind::RParen) {
      advance();
      return;
    }
    if (tok_.kind == TokenKind::End) throw ParseError(tok_.column, "missing ')'");
    throw ParseError(tok_.column, "missing ')' before " + detail::describe(tok_));
  }

  NodePtr parse_name() {
    const Token name = tok_;
    advance();
    if (name.text == "u" || name.text == "v" || name.text == "w") {
      Node n;
      n.op = Op::Var;
      n.var = name.text[0] - 'u';
      return std::make_shared<const Node>(std::move(n));
    }
    if (name.text == "pi") {
      Node n;
      n.op = Op::Number;
      n.value = std::numbers::pi;
      return std::make_shared<const Node>(std::move(n));
    }
    const std::optional<Func> func = detail::find_func(name.text);
    if (!func) {
      std::string message = "unknown name '" + std::string(name.text) + "'";
      if (auto hint = detail::nearest_name(name.text, tok_.kind == TokenKind::LParen)) {
        message += "; did you mean '" + std::string(*hint) + "'?";
      }
      throw ParseError(name.column, message);
    }
    if (tok_.kind != TokenKind::LParen) {
      throw ParseError(tok_.column, "expected '(' after '" + std::string(name.text) + "', found " +
                                        detail::describe(tok_));
    }
    Nest nest(*this, tok_.column);
    advance();
    Node n;
    n.op = Op::Call;
    n.func = *func;
    if (tok_.kind != TokenKind::RParen) {
      n.args.push_back(parse_expr());
      while (tok_.kind == TokenKind::Comma) {
        advance();
        n.args.push_back(parse_expr());
      }
    }
    expect_close();
    const auto want = static_cast<std::size_t>(arity(*func));
    if (n.args.size() != want) {
      throw ParseError(name.column, std::string(name.text) + " expects " + std::to_string(want) +
                                        (want == 1 ? " argument" : " arguments") + ", got " +
                                        std::to_string(n.args.size()));
    }
    return std::make_shared<const Node>(std::move(n));
  }

  detail::Lexer lexer_;
  Token tok_;
  int depth_ = 0;
};

}  // namespace

NodePtr parse(std::string_view text) {
  if (text.size() > kMaxExpressionBytes) {
    throw ParseError(static_cast<int>(kMaxExpressionBytes) + 1,
                     "expression is longer than " + std::to_string(kMaxExpressionBytes) +
                         " bytes");
  }
  return Parser(text).parse_all();
}

}  // namespace tpps::expr
