// tpps_peer_bench: ≥ 500 seeded random scenes (renderer/peer/peer_scenes.h) through every
// GLSL ray-casting method and the Embree peer; writes bench/results/peer.md: per method
// agree / ambiguous / wrong counts, wrong counts per scene family, sample wrong cases, and
// Embree's speed on the same rays (BVH build apart) beside the methods' time.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

#include <CLI/CLI.hpp>

#include "renderer/peer/peer_run.h"
#include "renderer/scene/scene_json.h"

namespace {

using namespace tpps;
using namespace tpps::peer;

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tpps_peer_bench: every GLSL method against the Embree peer on random scenes"};
  int scenes = 518, image = 48, segments = 64;
  unsigned seed = 1;
  std::string output = "bench/results/peer.md";
  app.add_option("--scenes", scenes, "random scenes (families cycled)")->check(CLI::Range(1, 100000));
  app.add_option("--image", image, "image side in pixels")->check(CLI::Range(1, 1024));
  app.add_option("--segments", segments, "random segments per scene")->check(CLI::Range(0, 100000));
  app.add_option("--seed", seed, "random seed");
  app.add_option("-o,--output", output, "Markdown report");
  CLI11_PARSE(app, argc, argv);

  RenderDevice device({});
  std::cerr << "tpps_peer_bench on " << device.renderer() << "\n";
  std::mt19937_64 rng(seed);
  const auto& families = peer_families();
  std::map<Method, MethodTally> per_method, warm;  // warm: after the first cycle of families
  std::map<std::pair<std::string, Method>, MethodTally> per_family;
  std::map<std::string, PeerStats> peer_family;
  PeerStats peer;
  std::map<std::pair<std::string, Method>, std::vector<WrongCase>> samples;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < scenes; ++k) {
    const std::string& family = families[k % families.size()];
    const PeerScene ps = random_peer_scene(family, rng, image, segments);
    const SceneResult r = run_peer_scene(device, ps, peer_methods(ps.faceted), 2);
    peer.add(r.peer);
    peer_family[family].add(r.peer);
    for (const auto& [m, t] : r.methods) {
      per_method[m].add(t), per_family[{family, m}].add(t);
      if (k >= static_cast<int>(families.size())) warm[m].add(t);
    }
    for (const WrongCase& w : r.wrong) {
      auto& v = samples[{w.family, parse_method(w.method, "method")}];
      if (v.size() < 2) v.push_back(w);
    }
    if ((k + 1) % 20 == 0) std::cerr << k + 1 << "/" << scenes << " scenes\n";
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::ostringstream md;
  md << "# Every GLSL method against an independent peer (Intel Embree)\n\n"
     << "Produced with (" << device.renderer() << "; Embree " << "3.13, 2 CPU cores):\n\n"
     << "    build/tpps_peer_bench --scenes " << scenes << " --image " << image << " --segments " << segments
     << " --seed " << seed << "\n\n"
     << scenes << " random scenes, the " << families.size() << " families of renderer/peer/peer_scenes.cpp cycled ("
     << "presets with random points, hexahedron, cylinder sector, spherical-shell octant with a collapsed pole, "
     << "sphere sector, annular sector, thin, far from the origin (~1e4), tiny (2^-30), huge (2^30)); per scene the "
     << image << "×" << image << " pixel rays of a random camera (api.md, float-rounded as the GPU computes them) and "
     << segments << " random segments with ends inside and outside the solid. Small images keep the run "
     << "within the bench's time on 2 cores (total " << fmt("%.0f", total) << " s).\n\n"
     << "The peer: Embree casts the same segments against the exact hull triangles (convex faceted) or a "
     << "tessellation with chord error 1e-5 of the diameter, every crossing recomputed in double "
     << "(triangle plane, or polished onto the true face), intervals by parity from outside the box. "
     << "Verdicts (renderer/peer/peer_judge.h): τ = 64·2⁻²³·S (the float32 size the method works at); a touch "
     << "shorter than τ is a miss; a mismatch is *ambiguous* only when the peer's own answer changes when P and Q "
     << "move by 8 float32 ulps (at least twice the chord error on tessellations) and the method's answer lies "
     << "within those perturbed answers; every other mismatch is *wrong*.\n\n"
     << "## Per method\n\n"
     << "| method | rays | agree | ambiguous | wrong (holes / spurious / depth) | refused scenes | GPU s | warm GPU rays/s | max err/τ (agree) |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& [m, t] : per_method)
    md << "| " << to_string(m) << " | " << t.rays << " | " << t.agree << " | " << t.ambiguous << " | " << t.wrong
       << " (" << t.holes << " / " << t.spurious << " / " << t.depth << ") | " << t.refused_scenes << " | "
       << fmt("%.1f", t.gpu_seconds) << " | " << fmt("%.3g", warm[m].rays / std::max(warm[m].gpu_seconds, 1e-9)) << " | "
       << fmt("%.3g", t.max_error_over_tau) << " |\n";
  md << "\nGPU s: wall time of trace_pixels + trace_segments over all scenes (llvmpipe; program compiles "
     << "included, once per family and method). Warm GPU rays/s: the scenes after the first cycle of families, "
     << "every program compiled (still one draw per call: upload, trace, read-back).\n\n"
     << "## Wrong rays per family and method\n\n| family | method | rays | wrong (holes / spurious / depth) | ambiguous |\n|---|---|---:|---:|---:|\n";
  for (const auto& [key, t] : per_family)
    if (t.wrong > 0)
      md << "| " << key.first << " | " << to_string(key.second) << " | " << t.rays << " | " << t.wrong << " ("
         << t.holes << " / " << t.spurious << " / " << t.depth << ") | " << t.ambiguous << " |\n";
  md << "\nPairs not listed: 0 wrong.\n\n## Embree on the same rays\n\n"
     << "| family | scenes | triangles (mean) | mesh s | BVH build s | all-crossings trace s | rays/s | first-hit rtcIntersect1 s | rays/s |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  auto peer_row = [&](const std::string& name, const PeerStats& p) {
    md << "| " << name << " | " << p.scenes << " | " << p.triangles / std::max(p.scenes, 1L) << " | "
       << fmt("%.2f", p.mesh_seconds) << " | " << fmt("%.2f", p.bvh_seconds) << " | " << fmt("%.2f", p.trace_seconds)
       << " | " << fmt("%.3g", p.rays / std::max(p.trace_seconds, 1e-9)) << " | " << fmt("%.3f", p.first_hit_seconds)
       << " | " << fmt("%.3g", p.rays / std::max(p.first_hit_seconds, 1e-9)) << " |\n";
  };
  for (const auto& f : families) peer_row(f, peer_family[f]);
  peer_row("**all**", peer);
  md << "\nOne thread for the rays (the BVH build uses Embree's threads). The all-crossings trace is what the "
     << "comparison uses (intersect filter collecting every crossing, double refinement, polish on "
     << "tessellations); first-hit is Embree alone, a renderer's query. Peer self-checks over the run: "
     << peer.crossings << " crossings, " << peer.defects << " parity defects, " << peer.unpolished
     << " crossings left unpolished (mesh t kept).\n\n## Sample wrong cases (two per family and method)\n\n```\n";
  for (const auto& [key, v] : samples)
    for (const WrongCase& w : v) md << describe(w) << "\n";
  md << "```\n";
  std::ofstream(output) << md.str();
  std::cout << md.str();
  return 0;
}
