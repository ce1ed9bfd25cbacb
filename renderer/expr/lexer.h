#pragma once
// Tokeniser for the weight-expression language; internal to the expr module.
#include <string>
#include <string_view>

namespace tpps::expr::detail {

enum class TokenKind { Number, Ident, Plus, Minus, Star, Slash, Caret, LParen, RParen, Comma, End };

/// One token: its kind, its text in the source, its 1-based byte column and (Number) value.
struct Token {
  TokenKind kind = TokenKind::End;
  std::string_view text;
  int column = 1;
  double value = 0.0;
};

/// Produces tokens on demand so that errors are reported in source order. Throws
/// ParseError for an unexpected character, a malformed number or one out of float range.
class Lexer {
 public:
  explicit Lexer(std::string_view text) : text_(text) {}
  /// The next token; End (with column = size + 1) once the text is used up.
  Token next();

 private:
  Token lex_number(std::size_t start);
  std::string_view text_;
  std::size_t pos_ = 0;
};

/// How a token is quoted in error messages: 'sin', '*', a long lexeme shortened with "...".
std::string describe(const Token& token);

}  // namespace tpps::expr::detail
