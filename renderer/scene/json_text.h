#pragma once
// Strict JSON text -> value, the one way JSON enters tpps (HTTP bodies, CLI files, batch
// lines, golden scenes). Beyond RFC 8259 syntax it refuses what would otherwise reach
// hashing, encoding or recursion unchecked: nesting deeper than kMaxJsonDepth (recursive
// dump/compare of such a value overflows the stack), a key repeated in one object (which
// one wins is undefined across parsers), and invalid UTF-8. Errors never echo input bytes.
#include <cstddef>
#include <string_view>

#include <nlohmann/json.hpp>

namespace tpps {

/// Deepest nesting of arrays/objects accepted (the schema itself needs fewer than 8).
inline constexpr std::size_t kMaxJsonDepth = 256;

/// Parses `text` into a value. Throws UserError(kind "invalid_json") naming the byte offset
/// (syntax, UTF-8, numbers beyond double range), or the JSON path (too deep, duplicate key).
nlohmann::json parse_json_text(std::string_view text);

}  // namespace tpps
