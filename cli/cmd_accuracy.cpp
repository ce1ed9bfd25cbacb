// `tpps accuracy SCENE.json --method M [--against exact] [-o report.json] [--heatmap x.png]`:
// a method measured against the exact oracle, pixel by pixel.
#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/scene_set.h"
#include "renderer/accuracy/accuracy_report.h"
#include "renderer/accuracy/curved_accuracy.h"
#include "renderer/geometry/solid_facts.h"
#include "renderer/image/image_encode.h"
#include "renderer/scene/scene_json.h"

namespace tpps::cli {

namespace {
struct AccuracyArgs {
  std::string scene, method, against = "exact", output, heatmap, backend;
  std::vector<std::string> sets;
  int width = 0, height = 0;
  long max_wrong = -1;  // --max-wrong; -1: no threshold
  double ambiguous_ulps = Tolerance{}.ambiguous_ulps, depth_relative = Tolerance{}.depth_relative;
};

// Exit 3 (a check failed) when --max-wrong is given and more pixels than it are wrong.
int threshold_exit(long wrong, long max_wrong) {
  if (max_wrong < 0 || wrong <= max_wrong) return kExitOk;
  std::cerr << "tpps accuracy: threshold not met: " << wrong << " wrong pixels, --max-wrong " << max_wrong << "\n";
  return kExitCheckFailed;
}

int run_accuracy_command(const AccuracyArgs& a) {
  const std::vector<SceneSet> sets = parse_sets(a.sets);
  nlohmann::json request = parse_json_text(read_input(a.scene));
  apply_sets(request, sets);
  if (request.is_object()) {
    if (!a.method.empty()) request["method"] = a.method;
    if (a.width || a.height) {
      auto& image = request["image"];
      if (image.is_null()) image = nlohmann::json::object();
      if (image.is_object()) {
        if (a.width) image["width"] = a.width;
        if (a.height) image["height"] = a.height;
      }
    }
  }
  Scene scene = parse_scene(request);
  AccuracyOptions options;
  options.method = scene.method;
  options.against = a.against == "reference" ? Method::Exact : parse_method(a.against, "--against");
  options.tolerance = {a.ambiguous_ulps, a.depth_relative};
  options.heatmap = !a.heatmap.empty();
  RenderDevice device(backend_options(a.backend));
  bool faceted = true;
  for (const Solid& s : scene.solids) faceted = faceted && solid_facts(s, false).faces.convex_faceted;
  if (!faceted || a.against == "reference") {  // curved or non-convex: the CPU reference
    // The reference comparison reports counts and |Δt| only: refuse a heat map rather than
    // write none.
    if (options.heatmap)
      throw UserError("--heatmap",
                      "a heat map needs the exact oracle (a convex faceted scene, --against exact); this scene is "
                      "compared with the CPU reference, which reports counts and |dt| only",
                      "bad_input");
    const CurvedAccuracy curved = run_curved_accuracy(device, scene, scene.method, a.depth_relative);
    const std::string text = curved_accuracy_json(curved).dump(2) + "\n";
    if (a.output.empty()) std::cout << text;
    else write_file_atomic(a.output, std::vector<unsigned char>(text.begin(), text.end()));
    return threshold_exit(curved.holes + curved.spurious + curved.depth_off, a.max_wrong);
  }
  const AccuracyReport report = run_accuracy(device, scene, options);
  const std::string text = accuracy_json(report).dump(2) + "\n";
  if (a.output.empty()) {
    std::cout << text;
  } else {
    write_file_atomic(a.output, std::vector<unsigned char>(text.begin(), text.end()));
    const Tally& t = report.tally;
    std::cout << a.output << ": " << t.segments << " pixels, " << t.wrong << " wrong, " << t.ambiguous
              << " ambiguous, max |dt| " << report.t_error.max << "\n";
  }
  if (options.heatmap) write_file_atomic(a.heatmap, encode_png(report.heatmap, {{"method", to_string(report.method)}}));
  return threshold_exit(report.tally.wrong, a.max_wrong);
}
}  // namespace

static void register_accuracy(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<AccuracyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "accuracy",
      "Compare a method with the exact oracle through the same pixel rays (coverage, depth, normal,\n"
      "solver statistics) and print the report as JSON.\n"
      "  tpps accuracy examples/tetrahedron.json --method newton-fd --heatmap errors.png");
  cmd->add_option("scene", args->scene, "scene JSON file, or - for stdin")->required();
  cmd->add_option("--method", args->method, "method under test (overrides \"method\")");
  cmd->add_option("--against", args->against,
                  "reference: exact (default; convex faceted solids) or reference (the CPU double-precision "
                  "reference, used automatically for curved or non-convex solids)");
  cmd->add_option("-o,--output", args->output, "write the JSON report here instead of stdout");
  cmd->add_option("--heatmap", args->heatmap, "write a PNG of where the errors are (against the exact oracle only; refused for the CPU reference)");
  cmd->add_option("--width", args->width, "image width (overrides image.width)")->check(CLI::Range(1, 8192));
  cmd->add_option("--height", args->height, "image height (overrides image.height)")->check(CLI::Range(1, 8192));
  cmd->add_option("--ambiguous-ulps", args->ambiguous_ulps, "perturbation radius in float32 ulps of the scene size: a mismatch is ambiguous only when the exact answer for the segment moved this far agrees with the method (default 8)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--depth-tolerance", args->depth_relative, "depth tolerance, relative to the solid's diameter")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-wrong", args->max_wrong,
                  "threshold for CI: exit 3 when more pixels than this are wrong (holes, spurious hits, depth)")
      ->check(CLI::Range(0L, 1L << 40));
  add_set_option(*cmd, args->sets);
  add_backend_option(*cmd, args->backend);
  cmd->callback([args, &exit_code] { exit_code = guarded("accuracy", [&] { return run_accuracy_command(*args); }); });
}

TPPS_REGISTER_COMMAND(40, register_accuracy);

}  // namespace tpps::cli
