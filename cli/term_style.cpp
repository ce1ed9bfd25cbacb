#include "cli/term_style.h"

#include <cstdlib>

#include <unistd.h>

namespace tpps::cli {

bool colour_enabled(int fd) {
  const char* no_color = std::getenv("NO_COLOR");
  if (no_color != nullptr && no_color[0] != '\0') return false;
  return ::isatty(fd) == 1;
}

std::string paint(const std::string& text, Colour colour, bool enabled) {
  if (!enabled) return text;
  const char* code = colour == Colour::Green ? "32" : colour == Colour::Red ? "31" : "33";
  return std::string("\033[") + code + "m" + text + "\033[0m";
}

}  // namespace tpps::cli
