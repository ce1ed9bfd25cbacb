#pragma once
// HTTP content negotiation (RFC 9110 §12.5.1): an Accept header parsed into media ranges
// with q-values, and the best of the types a route can produce.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tpps::server {

/// One element of Accept: "image/*;q=0.5" -> {"image", "*", {}, 0.5}.
struct MediaRange {
  std::string type, subtype;  // lower case; "*" for a wildcard
  std::vector<std::string> parameters;  // media-type parameters before q ("level=1"), lower case
  double q = 1.0;
};

/// The media ranges of an Accept header value, in order. Elements that are not
/// type/subtype, or whose q is not a number in [0, 1], are dropped (RFC 9110 lets a
/// recipient ignore what it cannot parse).
std::vector<MediaRange> parse_accept(std::string_view header);

/// The quality of `media_type` ("image/png") under `ranges`: the q of the most specific
/// range that matches it (type/subtype over type/* over */*; a range with parameters only
/// matches a type that has them, and ours have none), 0 when none matches.
double quality(const std::vector<MediaRange>& ranges, std::string_view media_type);

/// The best of `available` (in the server's order of preference, which breaks ties) for
/// an Accept header: the first when there is none (or nothing in it parses), nullopt
/// when every type has q = 0 (answer 406).
std::optional<std::string> negotiate(const std::optional<std::string>& accept, const std::vector<std::string>& available);

}  // namespace tpps::server
