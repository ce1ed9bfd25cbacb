// tpps: render solids defined in point calculus (subcommands over tpps_core).
#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"

int main(int argc, char** argv) {
  CLI::App app{
      "tpps renders solids defined in point calculus, M(u,v,w) = Σ Pᵢ·fᵢ(u,v,w), by casting one\n"
      "segment per pixel in a GLSL fragment program on a headless EGL context.\n"
      "Scenes are JSON (see api.md). Examples:\n"
      "  tpps render examples/tetrahedron.json -o out/tetrahedron.png --stats\n"
      "  tpps intersect examples/paper-example.json\n"
      "  tpps presets\n"
      "Exit codes: 0 ok, 1 internal error, 2 bad input.",
      "tpps"};
  app.set_version_flag("--version", std::string("tpps ") + TPPS_VERSION);
  app.require_subcommand(1);
  int exit_code = 0;
  for (const auto& registrar : tpps::cli::registered_commands()) registrar(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : tpps::cli::kExitBadInput;
  }
  return exit_code;
}
