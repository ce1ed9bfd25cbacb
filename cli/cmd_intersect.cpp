// `tpps intersect REQUEST.json|-`: where segments enter and leave a solid, as JSON.
#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/scene_set.h"
#include "renderer/api/render_api.h"
#include "renderer/scene/scene_json.h"

namespace tpps::cli {

static void register_intersect(CLI::App& app, int& exit_code) {
  struct Args {
    std::string request, backend;
    std::vector<std::string> sets;
    bool compact = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "intersect",
      "Intersect segments with a solid on the GPU path (the same GLSL as render) and print JSON.\n"
      "Request: {\"solid\": SOLID, \"segments\": [[[Px,Py,Pz],[Qx,Qy,Qz]], ...], \"method\": ...}\n"
      "  tpps intersect examples/paper-example.json");
  cmd->add_option("request", args->request, "intersect request JSON file, or - for stdin")->required();
  add_set_option(*cmd, args->sets);
  add_backend_option(*cmd, args->backend);
  cmd->add_flag("--compact", args->compact, "print the JSON on one line");
  cmd->callback([args, &exit_code] {
    exit_code = guarded("intersect", [&] {
      const std::vector<SceneSet> sets = parse_sets(args->sets);
      nlohmann::json json = parse_json_text(read_input(args->request));
      apply_sets(json, sets);
      IntersectRequest request = parse_intersect_request(json);
      RenderDevice device(backend_options(args->backend));
      nlohmann::json answer = intersect_segments(device, request);
      std::cout << answer.dump(args->compact ? -1 : 2) << "\n";
      return kExitOk;
    });
  });
}

TPPS_REGISTER_COMMAND(20, register_intersect);

}  // namespace tpps::cli
