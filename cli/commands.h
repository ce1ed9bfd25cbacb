#pragma once
// Each subcommand registers itself on the top-level app; its callback stores the exit code.
#include <CLI/CLI.hpp>

namespace tpps::cli {

void register_render(CLI::App& app, int& exit_code);
void register_intersect(CLI::App& app, int& exit_code);
void register_presets(CLI::App& app, int& exit_code);
void register_info(CLI::App& app, int& exit_code);

}  // namespace tpps::cli
