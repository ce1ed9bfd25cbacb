#pragma once
// Colour on a terminal only: ANSI colours when the stream is a TTY and NO_COLOR
// (https://no-color.org) is unset or empty; plain text in pipes, files and CI logs.
#include <string>

namespace tpps::cli {

/// True when output on file descriptor `fd` may be coloured: isatty(fd) and no NO_COLOR.
bool colour_enabled(int fd);

/// The colours the CLI uses: PASS/ok, FAIL/failed, UPDATED/warnings.
enum class Colour { Green, Red, Yellow };

/// `text` wrapped in the ANSI sequence for `colour` when `enabled`, else `text` unchanged.
std::string paint(const std::string& text, Colour colour, bool enabled);

}  // namespace tpps::cli
