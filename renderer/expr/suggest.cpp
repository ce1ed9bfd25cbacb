// Finds the known name nearest to a misspelt one, for parse error messages.
#include "renderer/expr/suggest.h"

#include <algorithm>
#include <array>
#include <string>
#include <vector>

namespace tpps::expr::detail {
namespace {

constexpr std::array<std::string_view, 4> kValueNames{"u", "v", "w", "pi"};
constexpr std::array<std::string_view, 14> kFunctionNames{
    "sin", "cos", "tan", "asin", "acos", "atan", "sqrt",
    "exp", "log", "abs", "min", "max", "pow", "sign"};

char lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

// Levenshtein distance, case-insensitive.
std::size_t distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::optional<std::string_view> nearest_name(std::string_view name, bool functions_only) {
  if (name.size() == 1) {
    // One letter is one edit away from u, v and w alike, so only a few single letters get
    // a hint: the Cartesian habit x, y, z for u, v, w; Euler's e; upper-case U, V, W.
    if (functions_only) return std::nullopt;
    switch (name[0]) {
      case 'x': case 'X': case 'u': case 'U': return kValueNames[0];
      case 'y': case 'Y': case 'v': case 'V': return kValueNames[1];
      case 'z': case 'Z': case 'w': case 'W': return kValueNames[2];
      case 'e': case 'E': return "exp(1)";
      default: return std::nullopt;
    }
  }
  if (name.size() > 64) return std::nullopt;  // nothing known is that long
  const std::size_t allowed = std::max<std::size_t>(1, name.size() / 3);
  std::optional<std::string_view> best;
  std::size_t best_distance = allowed + 1;
  auto consider = [&](std::string_view candidate) {
    const std::size_t d = distance(name, candidate);
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  };
  if (!functions_only) {
    for (std::string_view n : kValueNames) consider(n);
  }
  for (std::string_view n : kFunctionNames) consider(n);
  return best;
}

}  // namespace tpps::expr::detail
