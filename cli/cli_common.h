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

/// Exit codes of every subcommand, so a pipeline can tell them apart: ok; a failure of tpps
/// or its environment (internal error, I/O error writing an output); bad input the user can
/// fix (usage, scene, --set, environment variable); the command ran to its end but a check
/// it made did not pass (a golden or compare mismatch, a failed batch job, a threshold).
inline constexpr int kExitOk = 0, kExitFailure = 1, kExitBadInput = 2, kExitCheckFailed = 3;

/// The exit-code table shown in every `--help` footer (and README/api.md).
inline constexpr const char* kExitCodesHelp =
    "Exit codes: 0 ok; 1 internal or I/O error (a crash, disk full, unwritable output);\n"
    "2 bad input or usage (scene, --set, flag, TPPS_* variable; the message names it);\n"
    "3 a check failed (golden/compare mismatch, a failed batch job, a threshold not met).";

/// Adds --backend (auto|egl-device|egl-surfaceless|osmesa) to a subcommand.
void add_backend_option(CLI::App& cmd, std::string& backend);

/// The platform options from --backend and the environment (TPPS_GL_BACKEND, TPPS_EGL_DEVICE).
gl::PlatformOptions backend_options(const std::string& backend);

/// Runs `body`, mapping tpps::UserError to exit 2 and everything else (IoError included) to
/// exit 1, with one line "tpps <command>: error: ..." on stderr.
int guarded(const std::string& command, const std::function<int()>& body);

}  // namespace tpps::cli
