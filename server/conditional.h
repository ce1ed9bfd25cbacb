#pragma once
// Validators and conditional requests (RFC 9110 §8.8.3, §13.1.2): the strong ETag of a
// render answer and the If-None-Match test.
#include <string>
#include <string_view>

namespace tpps::server {

/// A strong entity tag ("\"3f2a...\"", 32 hex digits: two 64-bit FNV-1a hashes) of `key`,
/// which must hold everything the answer's bytes depend on.
std::string strong_etag(std::string_view key);

/// Whether an If-None-Match field value matches `etag`: "*" matches any current
/// representation; otherwise a comma-separated list of entity tags compared weakly
/// (W/"x" matches "x"). A malformed member matches nothing.
bool if_none_match(std::string_view field, std::string_view etag);

}  // namespace tpps::server
