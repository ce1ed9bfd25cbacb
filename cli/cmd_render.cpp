// `tpps render SCENE.json|- -o OUT.png|OUT.exr|-`: one scene to one image file, or to stdout.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <future>
#include <iostream>
#include <optional>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/scene_set.h"
#include "renderer/core/error.h"
#include "renderer/scene/methods.h"
#include "renderer/api/render_api.h"
#include "renderer/scene/scene_json.h"

namespace tpps::cli {

namespace {
struct RenderArgs {
  std::string scene, output, format, method, backend;
  std::vector<std::string> sets;
  int width = 0, height = 0;
  bool stats = false;
};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The output format: a file's extension; for stdout --format, else the scene's image.format
// (a --set of it included), else png. --format must agree with a file's extension.
std::string output_format(const nlohmann::json& request, const RenderArgs& a) {
  if (a.output == "-") {
    if (!a.format.empty()) return a.format;
    if (request.is_object() && request.contains("image") && request["image"].is_object() &&
        request["image"].contains("format") && request["image"]["format"].is_string())
      return request["image"]["format"].get<std::string>();  // parse_scene checks it
    return "png";
  }
  std::string ext = ends_with(a.output, ".png") ? "png" : ends_with(a.output, ".exr") ? "exr" : "";
  if (ext.empty())
    throw UserError("-o", "output must end in .png or .exr (or be - for stdout), got '" + a.output + "'", "bad_input");
  if (!a.format.empty() && a.format != ext)
    throw UserError("--format", "'" + a.format + "' contradicts the output file '" + a.output + "'", "bad_input");
  return ext;
}

// Command-line overrides go into the JSON so they are validated like the file's fields:
// --set first, then the dedicated flags (which win).
void apply_overrides(nlohmann::json& request, const RenderArgs& a, const std::vector<SceneSet>& sets) {
  apply_sets(request, sets);
  if (!request.is_object()) return;  // parse_scene reports it
  const std::string format = output_format(request, a);
  auto& image = request["image"];
  if (image.is_null()) image = nlohmann::json::object();
  if (!image.is_object()) return;
  if (a.width) image["width"] = a.width;
  if (a.height) image["height"] = a.height;
  image["format"] = format;
  if (!a.method.empty()) request["method"] = a.method;
}

int run_render(const RenderArgs& a) {
  const std::vector<SceneSet> sets = parse_sets(a.sets);  // a malformed --set before reading stdin
  if (a.output == "-" && ::isatty(STDOUT_FILENO))
    throw UserError("-o", "refusing to write a binary image to a terminal; redirect stdout or name a file",
                    "bad_output");
  const auto start = std::chrono::steady_clock::now();
  nlohmann::json request = parse_json_text(read_input(a.scene));
  apply_overrides(request, a, sets);
  const Scene scene = parse_scene(request);
  // The plan is made on a thread of its own while the GL context comes up (the device's
  // constructor waits for its render thread): the two do not depend on each other, and in a
  // fresh process each takes tens of milliseconds (a curved solid's enclosures, loading Mesa).
  // When no context comes up the plan is abandoned (it polls `abandon`), not waited for.
  std::atomic<bool> abandon{false};
  const gl::StopToken plan_stop{&abandon, std::nullopt};
  std::future<PreparedFrame> prepared =
      std::async(std::launch::async, [&scene, plan_stop] { return prepare_render(scene, plan_stop); });
  std::optional<RenderDevice> device;
  try {
    device.emplace(backend_options(a.backend));
  } catch (...) {
    abandon = true;
    throw;
  }
  RenderOutput out = render_prepared(*device, prepared.get(), scene.image);
  if (a.output == "-") {
    write_stdout(out.bytes);
  } else {
    write_file_atomic(a.output, out.bytes);
  }
  if (a.stats) {
    nlohmann::json stats = stats_json(out);
    stats["command_ms"] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::cerr << stats.dump() << "\n";
  }
  if (a.output != "-") std::cout << a.output << "\n";
  return kExitOk;
}
}  // namespace

static void register_render(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Render a scene (JSON, see api.md) to a PNG or EXR file, or to stdout.\n"
                "  tpps render examples/tetrahedron.json -o out/tetrahedron.png\n"
                "  cat scene.json | tpps render - -o frame.exr --width 1920 --height 1080 --stats\n"
                "  tpps render scene.json -o - --format exr --set /camera/orbit/theta=0.5 | consumer");
  cmd->add_option("scene", args->scene, "scene JSON file, or - for stdin")->required();
  cmd->add_option("-o,--output", args->output,
                  "output file; .png (8-bit RGBA) or .exr (float channels); - writes the image to stdout "
                  "(nothing else goes there)")
      ->required();
  cmd->add_option("--format", args->format,
                  "png|exr: the format for -o - (default: the scene's image.format, else png); with a file "
                  "it must match the extension")
      ->check(CLI::IsMember({"png", "exr"}));
  cmd->add_option("--width", args->width, "image width in pixels (overrides image.width)")->check(CLI::Range(1, 8192));
  cmd->add_option("--height", args->height, "image height in pixels (overrides image.height)")->check(CLI::Range(1, 8192));
  cmd->add_option("--method", args->method, "intersection method (overrides \"method\"): " + available_method_names() +
                                             " (api.md, Methods)");
  add_set_option(*cmd, args->sets);
  add_backend_option(*cmd, args->backend);
  cmd->add_flag("--stats", args->stats, "print timings as one JSON object on stderr");
  cmd->callback([args, &exit_code] { exit_code = guarded("render", [&] { return run_render(*args); }); });
}

TPPS_REGISTER_COMMAND(10, register_render);

}  // namespace tpps::cli
