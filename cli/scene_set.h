#pragma once
// `--set /json/pointer=value`: overrides one field of a request before it is parsed, so a
// pipeline can vary a scene without editing it (value: JSON if it parses, else a string).
// The request is then validated as usual, so a bad value is named like a bad file field.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace tpps::cli {

/// One parsed --set: where (RFC 6901 pointer) and what.
struct SceneSet {
  std::string text;  // the pointer as given, for messages
  nlohmann::json::json_pointer pointer;
  nlohmann::json value;
};

/// Adds a repeatable --set option to a subcommand.
void add_set_option(CLI::App& cmd, std::vector<std::string>& sets);

/// Parses each "POINTER=VALUE" (the first '=' splits; VALUE is JSON if it parses, else the
/// string itself). Throws UserError("--set", ...) for a malformed assignment or pointer.
std::vector<SceneSet> parse_sets(const std::vector<std::string>& sets);

/// Applies parsed sets in order; missing object members are created. Throws
/// UserError("--set", "POINTER: ...") when a pointer cannot name a field of `request`
/// (through a number or string, an array index that is not a number).
void apply_sets(nlohmann::json& request, const std::vector<SceneSet>& sets);

/// parse_sets then apply_sets.
void apply_sets(nlohmann::json& request, const std::vector<std::string>& sets);

}  // namespace tpps::cli
