#pragma once
// Shared helpers of the tpps subcommands: backend flags, exit codes (and, through
// cli/file_io.h, the input/output files).
#include <functional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/file_io.h"
#include "renderer/gl/platform.h"

namespace tpps::cli {

/// Exit codes of every subcommand: ok; a failure (internal error, I/O error writing output,
/// a failed job or comparison where documented); bad input the user can fix.
inline constexpr int kExitOk = 0, kExitFailure = 1, kExitBadInput = 2;

/// Adds --backend (auto|egl-device|egl-surfaceless|osmesa) to a subcommand.
void add_backend_option(CLI::App& cmd, std::string& backend);

/// The platform options from --backend and the environment (TPPS_GL_BACKEND, TPPS_EGL_DEVICE).
gl::PlatformOptions backend_options(const std::string& backend);

/// Runs `body`, mapping tpps::UserError to exit 2 and everything else (IoError included) to
/// exit 1, with one line "tpps <command>: error: ..." on stderr.
int guarded(const std::string& command, const std::function<int()>& body);

}  // namespace tpps::cli
