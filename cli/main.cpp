// tpps: render solids defined in point calculus (subcommands over tpps_core).
#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/env_flags.h"

int main(int argc, char** argv) {
  CLI::App app{
      "tpps renders solids defined in point calculus, M(u,v,w) = Σ Pᵢ·fᵢ(u,v,w), by casting one\n"
      "segment per pixel in a GLSL fragment program on a headless EGL context.\n"
      "Scenes are JSON (see api.md). Examples:\n"
      "  tpps render examples/tetrahedron.json -o out/tetrahedron.png --stats\n"
      "  tpps render - -o - --format exr --set /image/width=320 < scene.json > frame.exr\n"
      "  tpps intersect examples/paper-example.json\n"
      "  tpps presets",
      "tpps"};
  app.set_version_flag("--version", std::string("tpps ") + TPPS_VERSION);
  app.require_subcommand(1);
  app.footer(tpps::cli::kExitCodesHelp);  // CLI11 prints it under every subcommand's --help too
  int exit_code = 0;
  for (const auto& registrar : tpps::cli::registered_commands()) registrar(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    const std::string message = tpps::cli::name_env_source(app, e.what(), argc, argv);
    if (message == e.what()) {
      app.exit(e);
    } else {
      std::cerr << message << "\n";
    }
    return tpps::cli::kExitBadInput;
  }
  return exit_code;
}
