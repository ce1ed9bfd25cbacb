#include "bench/bench_embree.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <thread>

#include <glm/geometric.hpp>

#include "renderer/accuracy/compare.h"
#include "renderer/accuracy/trace.h"
#include "renderer/geometry/camera.h"
#include "renderer/peer/embree_peer.h"
#include "renderer/reference/curved_reference.h"
#include "renderer/resolve/resolved_scene.h"
#include "renderer/scene/scene_json.h"

namespace tpps::bench {

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// The pixel rays of `scene` at w x h, rounded to float as the GPU methods receive them.
std::vector<Segment> pixel_rays(json scene, int w, int h, double& size) {
  scene["image"]["width"] = w;
  scene["image"]["height"] = h;
  const ResolvedScene resolved = resolve_scene(parse_scene(scene));
  size = 0.0;
  for (const SolidFacts& f : resolved.facts) size = std::max(size, glm::length(f.bounds.hi - f.bounds.lo));
  std::vector<Segment> rays;
  rays.reserve(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) rays.push_back(float_rounded(pixel_segment(resolved.camera, x, y)));
  return rays;
}

// First hits of every ray, rows of rays split over `threads` threads.
std::vector<std::optional<double>> trace_all(const peer::EmbreePeer& peer, const std::vector<Segment>& rays, int threads) {
  std::vector<std::optional<double>> hits(rays.size());
  std::vector<std::thread> pool;
  const std::size_t chunk = (rays.size() + threads - 1) / threads;
  for (int k = 0; k < threads; ++k)
    pool.emplace_back([&, k] {
      const std::size_t end = std::min(rays.size(), (k + 1) * chunk);
      for (std::size_t i = k * chunk; i < end; ++i) hits[i] = peer.first_hit(rays[i]);
    });
  for (std::thread& t : pool) t.join();
  return hits;
}

// Embree's first hits against the reference's entry on the same rays, as run_curved_accuracy
// counts them (t_in only: rtcIntersect1 gives no exit).
json accuracy(const peer::EmbreePeer& peer, const Solid& solid, const json& scene, int w, int h, int threads) {
  double size = 0.0;
  const std::vector<Segment> rays = pixel_rays(scene, w, h, size);
  const std::vector<std::optional<double>> mine = trace_all(peer, rays, threads);
  const std::vector<SegmentHit> ref = reference_intersect_scene({solid}, rays);
  long hits_method = 0, hits_reference = 0, holes = 0, spurious = 0, off = 0, both = 0;
  double max_dt = 0.0, sum_dt = 0.0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    hits_method += mine[i].has_value();
    hits_reference += ref[i].hit;
    if (mine[i].has_value() != ref[i].hit) {
      (ref[i].hit ? holes : spurious) += 1;
      continue;
    }
    if (!ref[i].hit) continue;
    const double e = std::abs(*mine[i] - ref[i].t_in);
    ++both;
    max_dt = std::max(max_dt, e);
    sum_dt += e;
    if (e * glm::length(rays[i].q - rays[i].p) > Tolerance{}.depth_relative * size) ++off;
  }
  return {{"width", w},
          {"height", h},
          {"against", "reference"},
          {"t_compared", "t_in (first hit only)"},
          {"coverage",
           {{"pixels", static_cast<long>(rays.size())},
            {"hits_method", hits_method},
            {"hits_reference", hits_reference},
            {"mismatches", holes + spurious + off},
            {"wrong", holes + spurious + off},
            {"wrong_holes", holes},
            {"wrong_spurious", spurious},
            {"wrong_depth", off}}},
          {"depth", {{"pixels_both_hit", both}, {"t", {{"max", max_dt}, {"mean", both ? sum_dt / both : 0.0}}}}}};
}

}  // namespace

json embree_rows(const json& scene, const std::string& name, const std::vector<std::pair<int, int>>& sizes, int repeats,
                 int threads, bool quick, bool no_accuracy, int accuracy_w, int accuracy_h) {
  json rows = json::array();
  const Solid solid = parse_scene(scene).solids.at(0);
  // Chord tolerance relative to the solid's diameter: the default row, then the sweep (a user
  // picks the tessellation; finer costs build time and memory, not much trace time).
  std::vector<std::pair<double, std::string>> tolerances = {{1e-4, ""}};
  if (!quick)
    for (double tol : {1e-2, 1e-3, 1e-5}) tolerances.push_back({tol, "tolerance"});
  for (const auto& [tol, sweep] : tolerances) {
    const peer::EmbreePeer peer(solid, tol);
    const json acc = no_accuracy ? json(nullptr) : accuracy(peer, solid, scene, accuracy_w, accuracy_h, threads);
    for (auto [w, h] : sizes) {
      double size = 0.0;
      const std::vector<Segment> rays = pixel_rays(scene, w, h, size);
      trace_all(peer, rays, threads);  // warm caches
      std::vector<double> times;
      for (int i = 0; i < repeats; ++i) {
        const auto t0 = Clock::now();
        trace_all(peer, rays, threads);
        times.push_back(ms_since(t0));
      }
      std::sort(times.begin(), times.end());
      const double render_ms = times[times.size() / 2];
      json row = {{"scene", name},
                  {"width", w},
                  {"height", h},
                  {"series", "embree"},
                  {"method", "embree"},
                  {"sweep", sweep},
                  {"chord_tolerance", tol},
                  {"triangles", peer.mesh().triangles.size()},
                  {"mesh_ms", 1e3 * peer.mesh_seconds()},
                  {"bvh_ms", 1e3 * peer.bvh_seconds()},
                  {"threads", threads},
                  {"tessellation", nullptr},
                  {"compile_ms", 0.0},
                  {"render_ms", render_ms},
                  {"render_ms_min", times.front()},
                  {"readback_ms", 0.0},
                  {"encode_ms", 0.0},
                  {"mrays_per_s", double(w) * h / render_ms / 1000.0},
                  {"shaded_fraction", nullptr},
                  {"renderer", "Embree 3 (CPU, " + std::to_string(threads) + " threads)"},
                  {"accuracy", acc}};
      std::fprintf(stderr, "%-16s %4dx%-4d %-10s tol=%-9.0e %9.1f ms  %7.2f Mrays/s  %zu triangles, BVH %.0f ms  t_err_max %s\n",
                   name.c_str(), w, h, "embree", tol, render_ms, row["mrays_per_s"].get<double>(),
                   peer.mesh().triangles.size(), 1e3 * peer.bvh_seconds(),
                   acc.is_null() ? "-" : acc["depth"]["t"]["max"].dump().c_str());
      rows.push_back(row);
    }
  }
  return rows;
}

}  // namespace tpps::bench
