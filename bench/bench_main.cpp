// tpps_bench: scenes × methods × resolutions, side by side in one run: compile, render,
// read-back and encode times, Mrays/s, and depth error against the exact oracle (faceted
// scenes) or the CPU reference (curved ones); for curved scenes also Embree on the same pixel
// rays (bench_embree.h). Writes JSON rows; bench/plot.py draws the charts.
#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench/bench_e2e.h"
#include "bench/bench_embree.h"
#include "bench/bench_null.h"
#include "renderer/accuracy/accuracy_report.h"
#include "renderer/accuracy/curved_accuracy.h"
#include "renderer/geometry/solid_facts.h"
#include "renderer/image/image_encode.h"
#include "renderer/gl/render_device.h"
#include "renderer/plan/raster_growth.h"
#include "renderer/plan/render_plan.h"
#include "renderer/scene/scene_json.h"

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

struct Config {
  std::string label;   // series name in the chart
  std::string method;  // "null" or a method name
  double delta = 1e-3;
  int max_iterations = 100;
  std::string sweep;   // which parameter this row sweeps ("" = defaults)
  int tessellation = 32;  // tessellate, raster-newton: quads per face side (raster-newton 0: the plan picks it)
};

std::vector<Config> configs(bool faceted, bool quick) {
  std::vector<Config> c = {{"null", "null", 1e-3, 100, ""},
                           {"newton-fd", "newton-fd", 1e-3, 100, ""},
                           {"newton", "newton", 1e-3, 100, ""},
                           {"march", "march", 1e-3, 100, ""}};
  if (faceted) c.push_back({"planes", "planes", 1e-3, 100, ""});
  // The baseline a user would reach for: the faces as N x N quads, rasterized. Flat faces
  // are exact at N = 1; curved ones converge as 1/N².
  c.push_back({"tessellate", "tessellate", 1e-3, 100, "", faceted ? 1 : 32});
  // Curved solids: the coarse tessellation grown by its chord error, each fragment polished by
  // Newton (N picked per frame, 8, 12 or 16: renderer/plan/raster_growth.h).
  if (!faceted) c.push_back({"raster-newton", "raster-newton", 1e-3, 100, "", 0});
  if (!quick) {
    if (!faceted) {
      for (int n : {4, 8, 16, 64, 128, 256, 512}) c.push_back({"tessellate", "tessellate", 1e-3, 100, "tessellation", n});
      for (int n : {4, 8, 12, 16}) c.push_back({"raster-newton", "raster-newton", 1e-3, 100, "tessellation", n});
    }
    c.push_back({"newton-fd", "newton-fd", 1e-2, 100, "delta"});
    c.push_back({"newton-fd", "newton-fd", 1e-4, 100, "delta"});
    c.push_back({"newton-fd", "newton-fd", 1e-3, 10, "max_iterations"});
    c.push_back({"newton", "newton", 1e-3, 3, "max_iterations"});
    c.push_back({"newton", "newton", 1e-3, 6, "max_iterations"});
  }
  return c;
}

// "delta=0.01", "tessellation=64", ... for the progress lines.
std::string sweep_text(const Config& c) {
  if (c.sweep.empty()) return "";
  if (c.sweep == "delta") return "delta=" + std::to_string(c.delta);
  if (c.sweep == "tessellation") return "N=" + std::to_string(c.tessellation);
  return c.sweep + "=" + std::to_string(c.max_iterations);
}

// "28 %" of the image shaded by the fragment program, "-" for rasterized methods.
std::string shaded_text(const json& fraction) {
  if (fraction.is_null()) return "-";
  return std::to_string(static_cast<int>(std::lround(100.0 * fraction.get<double>()))) + " %";
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

json scene_with(json scene, const Config& c, int w, int h) {
  scene["image"]["width"] = w;
  scene["image"]["height"] = h;
  scene["image"]["format"] = "png";
  if (c.method != "null") scene["method"] = c.method;
  else scene["method"] = "newton";
  scene["method_options"] = {{"delta", c.delta}, {"max_iterations", c.max_iterations}};
  if (c.method == "tessellate") scene["method_options"] = {{"tessellation", c.tessellation}};
  if (c.method == "raster-newton" && c.tessellation > 0) scene["method_options"]["tessellation"] = c.tessellation;
  return scene;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tpps_bench: speed and accuracy of every method on the same scenes, in one run.\n"
               "  build/tpps_bench --quick -o bench/results/bench-quick.json\n"
               "  build/tpps_bench -o bench/results/bench.json && python3 bench/plot.py bench/results/bench.json"};
  bool quick = false;
  int repeats = 3;
  std::string output = "bench/results/bench.json";
  std::string examples = std::string(TPPS_SOURCE_DIR) + "/examples";
  int accuracy_w = 320, accuracy_h = 240;
  app.add_flag("--quick", quick, "640x480 only, default parameters only");
  app.add_option("--repeats", repeats, "timed renders per row (median reported)")->check(CLI::Range(1, 50));
  app.add_option("-o,--output", output, "JSON rows");
  app.add_option("--examples", examples, "directory with the scene files");
  std::vector<std::string> only_methods, only_scenes;
  bool no_accuracy = false, end_to_end_only = false;
  app.add_flag("--end-to-end-only", end_to_end_only, "only the end-to-end rows (plan to encoded bytes, PNG and EXR)");
  bool encoders = false;
  app.add_flag("--encoders", encoders, "also every PNG and EXR compression on one 1080p frame (encode ms, bytes)");
  app.add_option("--method", only_methods, "only these series (repeatable; null, newton-fd, newton, planes, march, tessellate, raster-newton, embree)");
  int embree_threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  app.add_option("--embree-threads", embree_threads, "threads for the embree series (default: every core, as llvmpipe uses)")
      ->check(CLI::Range(1, 256));
  app.add_option("--scene", only_scenes, "only these scenes (repeatable; tetrahedron, prism, cylinder-sector, or any examples/*.json name)");
  app.add_flag("--no-accuracy", no_accuracy, "skip the oracle comparison (timing experiments)");
  CLI11_PARSE(app, argc, argv);

  std::vector<std::string> scenes = {"tetrahedron", "prism", "cylinder-sector"};
  if (!only_scenes.empty()) scenes = only_scenes;
  auto wanted = [&](const Config& c) {
    return only_methods.empty() || std::find(only_methods.begin(), only_methods.end(), c.method) != only_methods.end();
  };
  std::vector<std::pair<int, int>> sizes = {{640, 480}};
  if (!quick) sizes.push_back({1920, 1080});

  tpps::RenderDevice device(tpps::gl::platform_options_from_env({}));
  std::cerr << "tpps_bench on " << device.renderer() << " (" << device.backend() << ")\n";
  // What a user waits for: the default method, from a parsed scene to encoded bytes.
  const json end_to_end = tpps::bench::end_to_end_rows(device, examples, {"tetrahedron"}, repeats);
  const json encoder = encoders ? tpps::bench::encoder_rows(device, examples, "tetrahedron", repeats) : json::array();
  json rows = json::array();
  for (const std::string& name : end_to_end_only ? std::vector<std::string>{} : scenes) {
    std::ifstream in(examples + "/" + name + ".json");
    if (!in) {
      std::cerr << "missing scene " << name << "\n";
      return 2;
    }
    json base = json::parse(in);
    const bool faceted = tpps::solid_facts(tpps::parse_scene(base).solids[0], false).faces.convex_faceted;
    for (const Config& c : configs(faceted, quick)) {
      if (!wanted(c)) continue;
      // Accuracy once per configuration, at a fixed resolution, against the oracle.
      json accuracy = nullptr;
      if (!faceted && c.method != "null" && !no_accuracy) {  // curved: the CPU reference
        tpps::Scene s = tpps::parse_scene(scene_with(base, c, accuracy_w, accuracy_h));
        json full = tpps::curved_accuracy_json(tpps::run_curved_accuracy(device, s, s.method));
        accuracy = {{"width", accuracy_w}, {"height", accuracy_h}, {"against", "reference"},
                    {"coverage", full["coverage"]}, {"depth", full["depth"]}};
      }
      if (faceted && c.method != "null" && !no_accuracy) {
        tpps::Scene s = tpps::parse_scene(scene_with(base, c, accuracy_w, accuracy_h));
        tpps::AccuracyOptions opt;
        opt.method = s.method;
        tpps::AccuracyReport r = tpps::run_accuracy(device, s, opt);
        json full = tpps::accuracy_json(r);
        accuracy = {{"width", accuracy_w}, {"height", accuracy_h}, {"coverage", full["coverage"]},
                    {"depth", full["depth"]}, {"normal", full["normal"]}};
      }
      for (auto [w, h] : sizes) {
        tpps::Scene s = tpps::parse_scene(scene_with(base, c, w, h));
        const tpps::ResolvedScene resolved = tpps::resolve_scene(s);
        tpps::RenderPlan plan = tpps::plan_render(resolved, tpps::kOutColor);
        // The grid drawn: the one asked for, or raster-newton's pick for this frame.
        const int grid = c.method == "raster-newton" ? tpps::raster_newton_grid(resolved, c.tessellation) : c.tessellation;
        if (c.method == "null") plan = tpps::bench::null_plan(std::move(plan));
        tpps::DrawResult first = device.draw(plan);  // compiles (or hits the cache)
        std::vector<double> render, readback;
        tpps::DrawResult last;
        for (int i = 0; i < repeats; ++i) {
          last = device.draw(plan);
          render.push_back(last.stats.render_ms);
          readback.push_back(last.stats.readback_ms);
        }
        const auto t0 = Clock::now();
        std::vector<unsigned char> png = tpps::encode_png(last.frame, {});
        const double encode_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        const double render_ms = median(render);
        json row = {{"scene", name},
                    {"width", w},
                    {"height", h},
                    {"series", c.label},
                    {"method", c.method},
                    {"sweep", c.sweep},
                    {"delta", c.delta},
                    {"max_iterations", c.max_iterations},
                    {"tessellation", plan.rasterized ? json(grid) : json(nullptr)},
                    {"compile_ms", first.stats.compile_ms},
                    {"render_ms", render_ms},
                    {"render_ms_min", *std::min_element(render.begin(), render.end())},
                    {"readback_ms", median(readback)},
                    {"encode_ms", encode_ms},
                    {"mrays_per_s", double(w) * h / render_ms / 1000.0},
                    {"shaded_fraction", plan.rasterized ? json(nullptr) : json(double(last.stats.shaded_pixels) / (double(w) * h))},
                    {"fragment_invocations", last.stats.fragment_invocations < 0 ? json(nullptr) : json(last.stats.fragment_invocations)},
                    {"renderer", device.renderer()},
                    {"accuracy", accuracy}};
        const std::string sweep = c.method == "raster-newton" && c.sweep.empty() ? "(N=" + std::to_string(grid) + ")" : sweep_text(c);
        std::fprintf(stderr, "%-16s %4dx%-4d %-10s %-15s %9.1f ms  %7.2f Mrays/s  shaded %5s  t_err_max %s\n",
                     name.c_str(), w, h, c.label.c_str(), sweep.c_str(),
                     render_ms, row["mrays_per_s"].get<double>(), shaded_text(row["shaded_fraction"]).c_str(),
                     accuracy.is_null() ? "-" : accuracy["depth"]["t"]["max"].dump().c_str());
        rows.push_back(row);
      }
    }
    const bool want_embree = only_methods.empty() ||
                             std::find(only_methods.begin(), only_methods.end(), "embree") != only_methods.end();
    if (!faceted && want_embree && base["solids"].size() == 1)  // the peer meshes one solid
      for (json& row : tpps::bench::embree_rows(base, name, sizes, repeats, embree_threads, quick, no_accuracy, accuracy_w,
                                                accuracy_h))
        rows.push_back(std::move(row));
  }
  std::ofstream out(output + ".tmp");
  out << json{{"rows", rows}, {"end_to_end", end_to_end}, {"encoders", encoder}, {"repeats", repeats}, {"quick", quick}}.dump(1) << "\n";
  out.close();
  std::rename((output + ".tmp").c_str(), output.c_str());
  std::cerr << "wrote " << output << "\n";
  return 0;
}
