// `tpps render SCENE.json|- -o OUT.png|OUT.exr`: one scene to one image file.
#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "renderer/error.h"
#include "renderer/methods.h"
#include "renderer/render_api.h"
#include "renderer/scene_json.h"

namespace tpps::cli {

namespace {
struct RenderArgs {
  std::string scene, output, method, backend;
  int width = 0, height = 0;
  bool stats = false;
};

// Command-line overrides go into the JSON so they are validated like the file's fields.
void apply_overrides(nlohmann::json& request, const RenderArgs& a) {
  if (!request.is_object()) return;  // parse_scene reports it
  auto& image = request["image"];
  if (image.is_null()) image = nlohmann::json::object();
  if (!image.is_object()) return;
  if (a.width) image["width"] = a.width;
  if (a.height) image["height"] = a.height;
  const std::string& o = a.output;
  auto ends_with = [&](const char* ext) {
    std::string e(ext);
    return o.size() >= e.size() && o.compare(o.size() - e.size(), e.size(), e) == 0;
  };
  if (ends_with(".png")) image["format"] = "png";
  else if (ends_with(".exr")) image["format"] = "exr";
  else throw UserError("-o", "output must end in .png or .exr, got '" + o + "'", "bad_input");
  if (!a.method.empty()) request["method"] = a.method;
}

int run_render(const RenderArgs& a) {
  nlohmann::json request = parse_json_text(read_input(a.scene));
  apply_overrides(request, a);
  Scene scene = parse_scene(request);
  RenderDevice device(backend_options(a.backend));
  RenderOutput out = render_scene(device, scene);
  write_file_atomic(a.output, out.bytes);
  if (a.stats) std::cerr << stats_json(out).dump() << "\n";
  std::cout << a.output << "\n";
  return kExitOk;
}
}  // namespace

static void register_render(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Render a scene (JSON, see api.md) to a PNG or EXR file.\n"
                "  tpps render examples/tetrahedron.json -o out/tetrahedron.png\n"
                "  cat scene.json | tpps render - -o frame.exr --width 1920 --height 1080 --stats");
  cmd->add_option("scene", args->scene, "scene JSON file, or - for stdin")->required();
  cmd->add_option("-o,--output", args->output, "output file; .png (8-bit RGBA) or .exr (float channels)")->required();
  cmd->add_option("--width", args->width, "image width in pixels (overrides image.width)")->check(CLI::Range(1, 8192));
  cmd->add_option("--height", args->height, "image height in pixels (overrides image.height)")->check(CLI::Range(1, 8192));
  cmd->add_option("--method", args->method, "intersection method (overrides \"method\"): " + available_method_names() +
                                             " (api.md, Methods)");
  add_backend_option(*cmd, args->backend);
  cmd->add_flag("--stats", args->stats, "print timings as one JSON object on stderr");
  cmd->callback([args, &exit_code] { exit_code = guarded("render", [&] { return run_render(*args); }); });
}

TPPS_REGISTER_COMMAND(10, register_render);

}  // namespace tpps::cli
