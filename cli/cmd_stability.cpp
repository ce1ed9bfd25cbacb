// `tpps stability [--method M]... [-o table.json]`: the adversarial families × methods table.
#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "renderer/accuracy/stability_run.h"
#include "renderer/scene/scene_json.h"

namespace tpps::cli {

namespace {
struct StabilityArgs {
  std::vector<std::string> methods;
  std::string output, backend;
  std::uint64_t seed = 1;
  int segments = 2048, solids = 8;
  long max_wrong = -1;  // --max-wrong per row; -1: no threshold
  bool json = false;
};

int run_stability_command(const StabilityArgs& a) {
  std::vector<Method> methods;
  for (const std::string& name : a.methods) methods.push_back(parse_method(name, "--method"));
  if (methods.empty())
    for (const MethodInfo& m : tpps::methods())
      if (m.available && m.method != Method::Auto && !m.rasterized) methods.push_back(m.method);  // segments, not images
  const Tolerance tolerance;
  RenderDevice device(backend_options(a.backend));
  const auto rows = run_stability(device, stability_families(a.seed, a.segments, a.solids), methods, tolerance);
  const nlohmann::json table = stability_json(rows, tolerance);
  if (!a.output.empty()) {
    const std::string text = table.dump(2) + "\n";
    write_file_atomic(a.output, std::vector<unsigned char>(text.begin(), text.end()));
  }
  if (a.json) std::cout << table.dump(2) << "\n";
  else std::cout << stability_markdown(rows);
  int code = kExitOk;
  for (const StabilityRow& row : rows) {
    if (a.max_wrong < 0 || row.tally.wrong <= a.max_wrong) continue;
    std::cerr << "tpps stability: threshold not met: " << row.family << " × " << to_string(row.method) << ": "
              << row.tally.wrong << " wrong segments, --max-wrong " << a.max_wrong << "\n";
    code = kExitCheckFailed;
  }
  return code;
}
}  // namespace

static void register_stability(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<StabilityArgs>();
  CLI::App* cmd = app.add_subcommand(
      "stability",
      "Run the adversarial segment families (vertices, edges, face planes, grazing rays, slivers,\n"
      "offset/scaled coordinates, eye inside, ends on a face, degenerate faces, generic control)\n"
      "with each method against the exact oracle; print a markdown table.\n"
      "  tpps stability --method newton-fd -o stability.json");
  cmd->add_option("--method", args->methods, "method(s) to test (repeatable; default: every available ray method; tessellate renders images and has no segment mode)");
  cmd->add_option("-o,--output", args->output, "also write the table as JSON here");
  cmd->add_option("--seed", args->seed, "random seed of the families (default 1)");
  cmd->add_option("--segments", args->segments, "segments per family (default 2048)")->check(CLI::Range(8, 1 << 20));
  cmd->add_option("--solids", args->solids, "random solids per family (default 8)")->check(CLI::Range(1, 1024));
  cmd->add_option("--max-wrong", args->max_wrong,
                  "threshold for CI: exit 3 when any family × method row has more wrong segments than this")
      ->check(CLI::Range(0L, 1L << 40));
  cmd->add_flag("--json", args->json, "print the JSON table instead of markdown");
  add_backend_option(*cmd, args->backend);
  cmd->callback([args, &exit_code] { exit_code = guarded("stability", [&] { return run_stability_command(*args); }); });
}

TPPS_REGISTER_COMMAND(41, register_stability);

}  // namespace tpps::cli
