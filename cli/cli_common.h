#pragma once
// Shared helpers of the tpps subcommands: input/output files, backend flags, exit codes.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "renderer/gl/platform.h"

namespace tpps::cli {

/// Exit codes of every subcommand.
inline constexpr int kExitOk = 0, kExitFailure = 1, kExitBadInput = 2;

/// Reads a whole file, or stdin for "-". Throws UserError("", "cannot read ...").
std::string read_input(const std::string& path);

/// Writes bytes to `path` through a temporary file in the same directory and a rename, so
/// a reader never sees a partial file. Throws UserError when the directory is unwritable.
void write_file_atomic(const std::string& path, const std::vector<unsigned char>& bytes);

/// Adds --backend (auto|egl-device|egl-surfaceless|osmesa) to a subcommand.
void add_backend_option(CLI::App& cmd, std::string& backend);

/// The platform options from --backend and the environment (TPPS_GL_BACKEND, TPPS_EGL_DEVICE).
gl::PlatformOptions backend_options(const std::string& backend);

/// Runs `body`, mapping tpps::UserError to exit 2 and everything else to exit 1, with one
/// line "tpps <command>: error: ..." on stderr.
int guarded(const std::string& command, const std::function<int()>& body);

}  // namespace tpps::cli
