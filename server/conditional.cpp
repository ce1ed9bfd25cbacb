#include "server/conditional.h"

#include "renderer/core/hash.h"

#include <cstdint>
#include <cstdio>

namespace tpps::server {

std::string strong_etag(std::string_view key) {
  const std::array<std::uint64_t, 2> d = digest128({key});
  return "\"" + hex64(d[0]) + hex64(d[1]) + "\"";
}

namespace {
std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}
std::string_view opaque(std::string_view tag) {  // W/"x" and "x" -> "x" (weak comparison)
  if (tag.substr(0, 2) == "W/") tag.remove_prefix(2);
  return tag;
}
}  // namespace

bool if_none_match(std::string_view field, std::string_view etag) {
  field = trim(field);
  if (field == "*") return true;
  const std::string_view mine = opaque(etag);
  std::size_t pos = 0;
  while (pos < field.size()) {
    // An entity-tag is [W/]"<etagc*>": find its closing quote (commas may sit inside).
    std::size_t start = field.find_first_not_of(" \t,", pos);
    if (start == std::string_view::npos) break;
    std::size_t quote = field.find('"', start);
    if (quote == std::string_view::npos) break;
    std::size_t close = field.find('"', quote + 1);
    if (close == std::string_view::npos) break;
    const std::string_view prefix = field.substr(start, quote - start);
    if ((prefix.empty() || prefix == "W/") && field.substr(quote, close - quote + 1) == mine) return true;
    pos = close + 1;
  }
  return false;
}

}  // namespace tpps::server
