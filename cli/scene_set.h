#pragma once
// `--set /json/pointer=value`: overrides one field of a request before it is parsed, so a
// pipeline can vary a scene without editing it (value: JSON if it parses, else a string).
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace tpps::cli {

/// Adds a repeatable --set option to a subcommand.
void add_set_option(CLI::App& cmd, std::vector<std::string>& sets);

/// Applies each "POINTER=VALUE" in order (RFC 6901 pointer; missing objects are created).
/// Throws UserError("--set", ...) for a malformed assignment or pointer.
void apply_sets(nlohmann::json& request, const std::vector<std::string>& sets);

}  // namespace tpps::cli
