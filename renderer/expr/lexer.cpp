// Splits expression text into tokens (numbers, names, operators, parentheses, commas).
#include "renderer/expr/lexer.h"

#include <charconv>
#include <cstdio>

#include "renderer/expr/internal.h"

namespace tpps::expr::detail {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

int column_of(std::size_t pos) { return static_cast<int>(pos) + 1; }

// For a lexeme std::from_chars reported out of double range: true when it is because the
// value is tiny (underflow) rather than huge. Compares the decimal order of the first
// significant digit plus the exponent with zero.
bool underflows(std::string_view lexeme) {
  long long order = 0;  // decimal exponent of the first significant digit, before the e-part
  bool seen_point = false, seen_digit = false;
  long long digits_before_point = 0, zeros_after_point = 0;
  std::size_t i = 0;
  for (; i < lexeme.size() && lexeme[i] != 'e' && lexeme[i] != 'E'; ++i) {
    const char c = lexeme[i];
    if (c == '.') {
      seen_point = true;
    } else if (!seen_digit && c == '0') {
      if (seen_point) ++zeros_after_point;
    } else {
      if (!seen_digit && seen_point) order = -zeros_after_point - 1;
      seen_digit = true;
      if (!seen_point) ++digits_before_point;
    }
  }
  if (!seen_digit) return true;  // all zeros cannot overflow
  if (digits_before_point > 0) order = digits_before_point - 1;
  long long exponent = 0;
  if (i < lexeme.size()) {
    ++i;
    bool negative = false;
    if (i < lexeme.size() && (lexeme[i] == '+' || lexeme[i] == '-')) negative = lexeme[i++] == '-';
    for (; i < lexeme.size(); ++i) {
      if (exponent < 1'000'000'000) exponent = exponent * 10 + (lexeme[i] - '0');
    }
    if (negative) exponent = -exponent;
  }
  return order + exponent < 0;
}

std::string quote(std::string_view text) {
  constexpr std::size_t kShown = 32;
  std::string out = "'";
  out.append(text.substr(0, kShown));
  if (text.size() > kShown) out += "...";
  out += '\'';
  return out;
}

}  // namespace

std::string describe(const Token& token) {
  if (token.kind == TokenKind::End) return "end of expression";
  return quote(token.text);
}

Token Lexer::next() {
  while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
  Token t;
  t.column = column_of(pos_);
  if (pos_ >= text_.size()) {
    t.kind = TokenKind::End;
    return t;
  }
  const std::size_t start = pos_;
  const char c = text_[pos_];
  if (is_digit(c) || (c == '.' && pos_ + 1 < text_.size() && is_digit(text_[pos_ + 1]))) {
    return lex_number(start);
  }
  if (is_alpha(c)) {
    while (pos_ < text_.size() && (is_alpha(text_[pos_]) || is_digit(text_[pos_]))) ++pos_;
    t.kind = TokenKind::Ident;
    t.text = text_.substr(start, pos_ - start);
    return t;
  }
  switch (c) {
    case '+': t.kind = TokenKind::Plus; break;
    case '-': t.kind = TokenKind::Minus; break;
    case '*': t.kind = TokenKind::Star; break;
    case '/': t.kind = TokenKind::Slash; break;
    case '^': t.kind = TokenKind::Caret; break;
    case '(': t.kind = TokenKind::LParen; break;
    case ')': t.kind = TokenKind::RParen; break;
    case ',': t.kind = TokenKind::Comma; break;
    default: {
      const auto byte = static_cast<unsigned char>(c);
      if (byte >= 0x21 && byte < 0x7f) {
        throw ParseError(t.column, std::string("unexpected character '") + c + "'");
      }
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned>(byte));
      throw ParseError(t.column, std::string("unexpected byte ") + hex);
    }
  }
  ++pos_;
  t.text = text_.substr(start, 1);
  return t;
}

// number := digits ['.' digits*] | '.' digits, then optionally [eE] [+-] digits.
Token Lexer::lex_number(std::size_t start) {
  while (pos_ < text_.size() && is_digit(text_[pos_])) ++pos_;
  if (pos_ < text_.size() && text_[pos_] == '.') {
    ++pos_;
    while (pos_ < text_.size() && is_digit(text_[pos_])) ++pos_;
  }
  if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
    std::size_t p = pos_ + 1;
    if (p < text_.size() && (text_[p] == '+' || text_[p] == '-')) ++p;
    if (p >= text_.size() || !is_digit(text_[p])) {
      const std::string_view bad = text_.substr(start, p - start);
      throw ParseError(column_of(start), "malformed number " + quote(bad) +
                                             ": the exponent needs digits");
    }
    while (p < text_.size() && is_digit(text_[p])) ++p;
    pos_ = p;
  }
  Token t;
  t.kind = TokenKind::Number;
  t.column = column_of(start);
  t.text = text_.substr(start, pos_ - start);
  const char* first = t.text.data();
  const char* last = first + t.text.size();
  const auto [end, ec] = std::from_chars(first, last, t.value);
  if (ec == std::errc::result_out_of_range && end == last && underflows(t.text)) {
    t.value = 0.0;  // below double range: as good as zero (a float would flush it anyway)
    return t;
  }
  if (ec != std::errc() || end != last || !representable(t.value)) {
    throw ParseError(t.column, "number " + quote(t.text) + " is out of range (float allows " +
                                   "magnitudes up to 3.4e38)");
  }
  return t;
}

}  // namespace tpps::expr::detail
