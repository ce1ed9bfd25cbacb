#include "bench/bench_e2e.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>

#include "renderer/image/image_encode.h"
#include "renderer/api/render_api.h"
#include "renderer/scene/scene_json.h"

namespace tpps::bench {

namespace {
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

nlohmann::json end_to_end_rows(RenderDevice& device, const std::string& examples,
                               const std::vector<std::string>& scenes, int repeats) {
  nlohmann::json rows = nlohmann::json::array();
  for (const std::string& name : scenes) {
    std::ifstream in(examples + "/" + name + ".json");
    if (!in) continue;
    const nlohmann::json base = nlohmann::json::parse(in);
    for (auto [w, h] : {std::pair{640, 480}, std::pair{1920, 1080}}) {
      for (const char* format : {"png", "exr"}) {
        nlohmann::json request = base;
        request["image"]["width"] = w;
        request["image"]["height"] = h;
        request["image"]["format"] = format;
        request.erase("method");  // the default: auto
        const Scene scene = parse_scene(request);
        std::vector<double> total, plan, compile, render, readback, encode;
        std::size_t bytes = 0;
        Method method = Method::Auto;
        for (int i = 0; i <= repeats; ++i) {  // i = 0: the warm-up (compiles)
          const auto t0 = Clock::now();
          RenderOutput out = render_scene(device, scene);
          const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
          if (i == 0) {
            compile.push_back(out.stats.compile_ms);
            continue;
          }
          total.push_back(ms);
          plan.push_back(out.plan_ms);
          render.push_back(out.stats.render_ms);
          readback.push_back(out.stats.readback_ms);
          encode.push_back(out.encode_ms);
          bytes = out.bytes.size();
          method = out.method;
        }
        nlohmann::json row = {{"scene", name},
                              {"format", format},
                              {"width", w},
                              {"height", h},
                              {"method", to_string(method)},
                              {"total_ms", median(total)},
                              {"plan_ms", median(plan)},
                              {"compile_ms", compile[0]},
                              {"render_ms", median(render)},
                              {"readback_ms", median(readback)},
                              {"encode_ms", median(encode)},
                              {"bytes", bytes}};
        std::fprintf(stderr, "end-to-end %-12s %-3s %4dx%-4d total %7.1f ms = plan %5.1f + render %6.1f + read-back %5.1f + encode %6.1f (+ other); compile %.0f ms once; %zu bytes\n",
                     name.c_str(), format, w, h, row["total_ms"].get<double>(), row["plan_ms"].get<double>(),
                     row["render_ms"].get<double>(), row["readback_ms"].get<double>(),
                     row["encode_ms"].get<double>(), compile[0], bytes);
        rows.push_back(std::move(row));
      }
    }
  }
  return rows;
}

namespace {
double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}
}  // namespace

nlohmann::json encoder_rows(RenderDevice& device, const std::string& examples, const std::string& name, int repeats) {
  nlohmann::json rows = nlohmann::json::array();
  std::ifstream in(examples + "/" + name + ".json");
  if (!in) return rows;
  nlohmann::json request = nlohmann::json::parse(in);
  request["image"]["width"] = 1920;
  request["image"]["height"] = 1080;
  request.erase("method");
  for (const char* format : {"png", "exr"}) {
    request["image"]["format"] = format;
    const Scene scene = parse_scene(request);
    const RenderedFrame drawn = draw_frame(device, prepare_render(scene));
    const std::vector<std::string> names = std::string(format) == "png" ? std::vector<std::string>{"fast", "small"}
                                                                        : std::vector<std::string>{"none", "rle", "zips", "zip", "piz"};
    for (const std::string& c : names) {
      ImageOptions image = scene.image;
      if (image.format == ImageFormat::Png) image.png_compression = parse_png_compression(c, "c");
      else image.exr_compression = parse_exr_compression(c, "c");
      std::vector<double> wall, cpu;
      std::size_t bytes = 0;
      for (int i = 0; i < repeats; ++i) {
        const auto t0 = Clock::now();
        const double c0 = process_cpu_ms();
        bytes = encode_image(drawn.frame, image, {}).size();
        cpu.push_back(process_cpu_ms() - c0);
        wall.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      }
      nlohmann::json row = {{"format", format}, {"compression", c}, {"width", 1920}, {"height", 1080},
                            {"encode_ms", median(wall)}, {"encode_cpu_ms", median(cpu)}, {"bytes", bytes}};
      std::fprintf(stderr, "encoder %-3s %-5s 1920x1080: %7.1f ms (%7.1f ms CPU), %9zu bytes\n", format, c.c_str(),
                   median(wall), median(cpu), bytes);
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

}  // namespace tpps::bench
