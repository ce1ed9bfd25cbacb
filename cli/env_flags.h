#pragma once
// Flags from environment variables (12-factor style, for containers): one rule, every flag
// --foo-bar of a subcommand reads TPPS_FOO_BAR when it is not on the command line (the
// command line wins), through CLI11's envname(), so the value is converted and range-checked
// exactly like the flag's. A malformed value is an exit-2 error naming the variable.
#include <set>
#include <string>

#include <CLI/CLI.hpp>

namespace tpps::cli {

/// "--max-body" -> "TPPS_MAX_BODY".
std::string env_name_for_flag(const std::string& long_name);

/// Gives every option of `cmd` with a long name (except --help and those in `except`) its
/// TPPS_* variable, and makes CLI11 read them only when `cmd` is the subcommand being run
/// (a malformed TPPS_PORT must not break `tpps render`).
void add_env_names(CLI::App& cmd, const std::set<std::string>& except = {});

/// When the parse error `message` is about an option of a subcommand being run whose value
/// came from its environment variable (set, and the flag not among `argv`), the message
/// prefixed with "environment variable NAME='value': "; else `message` unchanged.
std::string name_env_source(const CLI::App& app, const std::string& message, int argc, const char* const* argv);

}  // namespace tpps::cli
