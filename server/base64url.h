#pragma once
// base64url (RFC 4648 §5), the scene of GET /v1/render?scene=...: a URL-safe text form of
// the JSON body, so a render has a URL a cache can key on.
#include <optional>
#include <string>
#include <string_view>

namespace tpps::server {

/// Decodes base64url, with or without '=' padding; nullopt when `text` holds any other
/// character, a '=' before the end, or a length no encoding produces.
std::optional<std::string> base64url_decode(std::string_view text);

/// Encodes without padding (the form the OpenAPI document and api.md show).
std::string base64url_encode(std::string_view bytes);

}  // namespace tpps::server
