// `tpps golden DIR`: render every NAME.json in DIR and compare it with NAME.png/NAME.exr beside
// it; on failure write NAME.actual.* and NAME.diff.png. `--update` blesses. The project's own
// golden tests run through this command.
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/image_compare.h"
#include "renderer/error.h"
#include "renderer/render_api.h"
#include "renderer/scene_json.h"

namespace tpps::cli {

namespace fs = std::filesystem;

namespace {
struct GoldenArgs {
  std::string dir, output_dir, backend;
  bool update = false;
};

void remove_quietly(const fs::path& p) {
  std::error_code ec;
  fs::remove(p, ec);
}

class GoldenRun {
 public:
  explicit GoldenRun(const GoldenArgs& a) : args_(a) {}

  int run() {
    std::error_code ec;
    if (!fs::is_directory(args_.dir, ec)) throw UserError("", "'" + args_.dir + "' is not a directory", "bad_input");
    std::vector<fs::path> scenes;
    for (fs::directory_iterator it(args_.dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string file = it->path().filename().string();
      std::error_code type_ec;
      if (it->is_regular_file(type_ec) && it->path().extension() == ".json" && file[0] != '.')
        scenes.push_back(it->path());
    }
    if (ec) throw UserError("", "cannot list '" + args_.dir + "': " + ec.message(), "bad_input");
    std::sort(scenes.begin(), scenes.end());
    if (scenes.empty()) throw UserError("", "no NAME.json scenes in '" + args_.dir + "'", "bad_input");
    out_dir_ = args_.output_dir.empty() ? fs::path(args_.dir) : fs::path(args_.output_dir);
    fs::create_directories(out_dir_, ec);
    if (!fs::is_directory(out_dir_)) throw UserError("--output-dir", "cannot create '" + out_dir_.string() + "'", "bad_output");
    device_ = std::make_unique<RenderDevice>(backend_options(args_.backend));
    std::size_t passed = 0, failed = 0;
    for (const fs::path& scene : scenes) (run_case(scene) ? passed : failed)++;
    std::cout << "golden: " << passed << (args_.update ? " updated, " : " passed, ") << failed << " failed ("
              << device_->backend() << ", " << device_->renderer() << ")\n";
    return failed ? kExitFailure : kExitOk;
  }

 private:
  // One scene; true when it passed (or was blessed).
  bool run_case(const fs::path& scene_path) {
    const std::string name = scene_path.stem().string();
    try {
      nlohmann::json request = parse_json_text(read_input(scene_path.string()));
      const Thresholds t = take_golden_thresholds(request);
      const Scene scene = parse_scene(request);
      const std::string ext = scene.image.format == ImageFormat::Exr ? ".exr" : ".png";
      const fs::path reference = scene_path.parent_path() / (name + ext);
      const fs::path actual = out_dir_ / (name + ".actual" + ext), diff = out_dir_ / (name + ".diff.png");
      const RenderOutput out = render_scene(*device_, scene);
      if (args_.update || !fs::exists(reference)) {
        write_file_atomic(reference.string(), out.bytes);
        remove_quietly(actual);
        remove_quietly(diff);
        if (args_.update) {
          std::cout << "UPDATED " << name << ": wrote " << reference.string() << "\n";
          return true;
        }
        std::cout << "FAIL " << name << ": no reference; wrote " << reference.string()
                  << " (check it, then commit it)\n";
        return false;
      }
      const Image expected = read_image(reference.string());
      const Image got = decode_image(out.bytes, name + ext);
      CompareResult r;
      try {
        r = compare_images(expected, got, t);
      } catch (const UserError& e) {
        write_file_atomic(actual.string(), out.bytes);
        std::cout << "FAIL " << name << ": " << e.message() << "; wrote " << actual.string() << "\n";
        return false;
      }
      char stats[160];
      std::snprintf(stats, sizeof stats, "max error %.4g, %zu failing pixels (%.3g%%, limit %.3g%% over %.4g)",
                    r.max_error, r.failing_pixels, r.failing_percent, t.failpercent, t.fail);
      if (r.pass) {
        remove_quietly(actual);
        remove_quietly(diff);
        std::cout << "PASS " << name << ": " << stats << "\n";
        return true;
      }
      write_file_atomic(actual.string(), out.bytes);
      write_diff_image(r, t, diff.string());
      std::cout << "FAIL " << name << ": " << stats << (r.hardfail ? " (hardfail)" : "") << "; wrote "
                << actual.string() << ", " << diff.string() << "\n";
      return false;
    } catch (const UserError& e) {
      std::cout << "FAIL " << name << ": " << e.what() << "\n";
      return false;
    }
  }

  GoldenArgs args_;
  fs::path out_dir_;
  std::unique_ptr<RenderDevice> device_;
};
}  // namespace

static void register_golden(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<GoldenArgs>();
  CLI::App* cmd = app.add_subcommand(
      "golden",
      "Golden-image tests: render every NAME.json in DIR and compare it with the NAME.png (or\n"
      "NAME.exr) beside it. Thresholds: the scene's optional \"golden\": {\"fail\": 0.02,\n"
      "\"failpercent\": 0.5, \"hardfail\": ...} (those are the defaults; see tpps compare).\n"
      "On failure writes NAME.actual.png and NAME.diff.png (beside the scene, or in\n"
      "--output-dir); a missing reference is written and counts as a failure.\n"
      "Exit 0 all passed, 1 some failed, 2 bad input.\n"
      "  tpps golden tests/golden --output-dir build/golden-out\n"
      "  tpps golden tests/golden --update        # bless the current renders");
  cmd->add_option("dir", args->dir, "directory of NAME.json scenes and their references")->required();
  cmd->add_flag("--update", args->update, "re-render every scene and overwrite its reference");
  cmd->add_option("--output-dir", args->output_dir, "where NAME.actual.* and NAME.diff.png go on failure");
  add_backend_option(*cmd, args->backend);
  cmd->callback([args, &exit_code] { exit_code = guarded("golden", [&] { return GoldenRun(*args).run(); }); });
}

TPPS_REGISTER_COMMAND(61, register_golden);

}  // namespace tpps::cli
