#pragma once
// "Did you mean ...?" for unknown names; internal to the expr module.
#include <optional>
#include <string_view>

namespace tpps::expr::detail {

/// The known name closest to `name` (case-insensitive edit distance, at most 1 edit per 3
/// letters and at least 1), or nothing when none is close. `functions_only` restricts the
/// candidates to function names (for a name followed by '('). Single letters only get the
/// fixed hints x/y/z -> u/v/w, U/V/W -> u/v/w and e -> exp(1).
std::optional<std::string_view> nearest_name(std::string_view name, bool functions_only);

}  // namespace tpps::expr::detail
