#pragma once
// Subcommand registry: each cmd_*.cpp registers itself with TPPS_REGISTER_COMMAND, so adding
// a subcommand never touches main.cpp. A registrar adds its subcommand to the app; its
// callback stores the exit code.
#include <functional>
#include <vector>

#include <CLI/CLI.hpp>

namespace tpps::cli {

using Registrar = std::function<void(CLI::App& app, int& exit_code)>;

/// Registrars in a stable order (by `order`, then registration).
std::vector<Registrar> registered_commands();

/// Records a registrar at static-initialisation time; use through TPPS_REGISTER_COMMAND.
struct CommandRegistration {
  CommandRegistration(int order, Registrar registrar);
};

}  // namespace tpps::cli

/// TPPS_REGISTER_COMMAND(order, function): order sorts `tpps --help` (render=10, ...).
#define TPPS_REGISTER_COMMAND_CAT2(a, b) a##b
#define TPPS_REGISTER_COMMAND_CAT(a, b) TPPS_REGISTER_COMMAND_CAT2(a, b)
#define TPPS_REGISTER_COMMAND(order, fn)                                                    \
  static const ::tpps::cli::CommandRegistration TPPS_REGISTER_COMMAND_CAT(tpps_command_, \
                                                                          __LINE__)(order, fn)
