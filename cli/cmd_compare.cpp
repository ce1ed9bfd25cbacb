// `tpps compare A B`: compare two images (PNG or EXR) the way the golden tests do.
#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/image_compare.h"
#include "renderer/core/error.h"

namespace tpps::cli {

namespace {
struct CompareArgs {
  std::string a, b, diff;
  Thresholds thresholds;
  bool json = false;
};

int run_compare(const CompareArgs& args) {
  const Image a = read_image(args.a), b = read_image(args.b);
  const CompareResult r = compare_images(a, b, args.thresholds);
  if (!args.diff.empty()) write_diff_image(r, args.thresholds, args.diff);
  if (args.json) {
    nlohmann::json j = compare_json(r, args.thresholds);
    j["a"] = args.a;
    j["b"] = args.b;
    if (!args.diff.empty()) j["diff"] = args.diff;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "compare " << args.a << " " << args.b << "\n" << compare_text(r, args.thresholds) << "\n";
  }
  return r.pass ? kExitOk : kExitCheckFailed;
}
}  // namespace

static void register_compare(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "Compare two images (PNG or EXR; EXR channel by channel, Z = +inf on both sides is equal).\n"
      "A pixel fails when a channel differs by more than --fail; the images fail when more than\n"
      "--failpercent % of the pixels fail or any value differs by more than --hardfail.\n"
      "Exit 0 pass, 3 the images differ, 1 an I/O error writing --diff, 2 bad input (unreadable,\n"
      "not a regular file, a header claiming more than 2^30 values, different size or channels).\n"
      "  tpps compare expected.png actual.png --fail 0.02 --failpercent 0.5 --diff diff.png");
  cmd->add_option("a", args->a, "first image (e.g. the reference)")->required();
  cmd->add_option("b", args->b, "second image")->required();
  cmd->add_option("--fail", args->thresholds.fail, "per-value error above which a pixel fails")
      ->default_val(1e-6)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--failpercent", args->thresholds.failpercent, "percentage of failing pixels allowed")
      ->default_val(0.0)
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--hardfail", args->thresholds.hardfail, "any error above this fails (default: none)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--diff", args->diff, "write a diff image (failing pixels red, others 10x error as grey)");
  cmd->add_flag("--json", args->json, "print the statistics as one JSON object");
  cmd->callback([args, &exit_code] {
    exit_code = guarded("compare", [&] {
      try {
        return run_compare(*args);
      } catch (const std::exception& e) {
        if (args->json) std::cout << nlohmann::json{{"pass", false}, {"error", e.what()}}.dump() << "\n";
        throw;
      }
    });
  });
}

TPPS_REGISTER_COMMAND(60, register_compare);

}  // namespace tpps::cli
