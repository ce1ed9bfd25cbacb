// `tpps presets` and `tpps info`: what tpps knows and what it runs on.
#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "renderer/scene/presets.h"
#include "renderer/gl/render_device.h"

namespace tpps::cli {

static void register_presets(CLI::App& app, int& exit_code) {
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("presets", "List the preset solids and their weight formulas.");
  cmd->add_flag("--json", *json, "print as JSON");
  cmd->callback([json, &exit_code] {
    nlohmann::json all = nlohmann::json::array();
    for (const Preset& p : presets()) {
      nlohmann::json weights = nlohmann::json::object();
      for (std::size_t i = 0; i < p.point_names.size(); ++i) weights[p.point_names[i]] = p.weights[i];
      all.push_back({{"name", p.name}, {"points", p.point_names}, {"weights", weights}, {"vertices", p.vertices}});
      if (!*json) {
        std::cout << p.name << "\n";
        for (std::size_t i = 0; i < p.point_names.size(); ++i)
          std::cout << "  " << p.point_names[i] << ": " << p.weights[i] << "\n";
        std::cout << "  vertices: " << p.vertices << "\n";
      }
    }
    if (*json) std::cout << all.dump(2) << "\n";
    exit_code = kExitOk;
  });
}

static void register_info(CLI::App& app, int& exit_code) {
  auto backend = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("info", "Show the GL backend tpps picks, the renderer and versions.");
  add_backend_option(*cmd, *backend);
  cmd->callback([backend, &exit_code] {
    exit_code = guarded("info", [&] {
      nlohmann::json devices = gl::list_egl_devices();
      RenderDevice device(backend_options(*backend));
      nlohmann::json info = {{"tpps", TPPS_VERSION},
                             {"backend", device.backend()},
                             {"backend_detail", device.backend_description()},
                             {"renderer", device.renderer()},
                             {"gl_version", device.gl_version()},
                             {"egl_devices", devices}};
      std::cout << info.dump(2) << "\n";
      return kExitOk;
    });
  });
}

TPPS_REGISTER_COMMAND(90, register_presets);
TPPS_REGISTER_COMMAND(91, register_info);

}  // namespace tpps::cli
