// Several solids in one image against the Embree peer (issue 13): `auto` renders curved and
// faceted solids together (raster-newton for the curved ones, the faceted ones drawn as their
// hulls and clipped by planes); each pixel must show the solid whose entry the peer finds
// nearest (one peer per solid), with that solid's entry and exit (peer_judge.h), for `auto`,
// `raster-newton` and `newton`. The check fails on a broken input: the same pixels judged
// against the peer of a solid moved by 2 % of its size.
#include <cstdio>
#include <fstream>
#include <memory>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "renderer/accuracy/trace.h"
#include "renderer/peer/embree_peer.h"
#include "renderer/peer/peer_judge.h"
#include "renderer/scene/scene_json.h"

namespace tpps::peer {
namespace {

RenderDevice& device() {
  static RenderDevice d({});
  return d;
}

nlohmann::json example(const std::string& name) {
  std::ifstream in(std::string(TPPS_SOURCE_DIR) + "/examples/" + name + ".json");
  return nlohmann::json::parse(in);
}

struct Tally {
  long pixels = 0, hits = 0, ambiguous = 0, wrong = 0, wrong_solid = 0;
};

// Judges every pixel ray of `scene` traced by `method` against one peer per solid of `peer_solids`.
Tally judge_pixels(const Scene& scene, const std::vector<Solid>& peer_solids, Method method) {
  std::vector<std::unique_ptr<EmbreePeer>> peers;
  for (const Solid& s : peer_solids) peers.push_back(std::make_unique<EmbreePeer>(s));
  const PixelTrace traced = trace_pixels(device(), scene, method);
  Tally t;
  for (std::size_t i = 0; i < traced.segments.size(); ++i) {
    const Segment& seg = traced.segments[i];
    const SegmentHit& hit = traced.hits[i];
    ++t.pixels;
    t.hits += hit.hit;
    std::vector<PeerAnswer> answers;
    int nearest = -1;
    double nearest_t = 0.0, nearest_tau = 0.0;
    for (std::size_t s = 0; s < peers.size(); ++s) {
      answers.push_back(peers[s]->trace(seg));
      const double tau = depth_tolerance(*peers[s], seg, method, {});
      const Summary sum = summarize(answers.back(), seg, tau);
      if (sum.hit && (nearest < 0 || sum.t_in < nearest_t)) nearest = static_cast<int>(s), nearest_t = sum.t_in, nearest_tau = tau;
    }
    // The solid the pixel shows is judged on its own peer; a miss against the nearest one.
    const int judged = hit.hit ? hit.solid : std::max(nearest, 0);
    if (judged < 0 || judged >= static_cast<int>(peers.size())) {  // no such solid: a broken frame
      ADD_FAILURE() << "pixel " << i << " names solid " << judged;
      ++t.wrong;
      continue;
    }
    const PeerComparison c = judge(*peers[judged], answers[judged], hit, seg, method);
    const double length = glm::length(seg.q - seg.p);
    // A solid nearer than the one shown, by more than τ, is a wrong pixel too.
    const bool behind = hit.hit && nearest >= 0 && nearest != hit.solid && (hit.t_in - nearest_t) * length > nearest_tau;
    if (c.verdict == PeerVerdict::Ambiguous && !behind) ++t.ambiguous;
    if (c.verdict == PeerVerdict::Wrong || behind) {
      ++t.wrong;
      t.wrong_solid += behind;
      if (t.wrong <= 3)
        std::printf("  wrong: %s pixel %zu solid %d (peer: %d) t %.9g..%.9g, peer %.9g..%.9g%s\n",
                    to_string(method).c_str(), i, hit.solid, nearest, hit.t_in, hit.t_out, c.peer.t_in, c.peer.t_out,
                    behind ? " (a nearer solid)" : "");
    }
  }
  return t;
}

TEST(SeveralSolidsVsPeer, EachPixelShowsTheNearestSolidWithItsEntryAndExit) {
  nlohmann::json behind = example("curved-and-faceted");
  behind["camera"] = {{"eye", {4.0, -0.5, 9.0}}, {"target", {1.0, 1.0, 0.5}}};  // the tetrahedron before the cylinder
  for (auto [name, request] : {std::pair{"curved-and-faceted", example("curved-and-faceted")},
                               std::pair{"multi-solid", example("multi-solid")}, std::pair{"behind", behind}}) {
    request["image"]["width"] = 160;
    request["image"]["height"] = 120;
    const Scene scene = parse_scene(request);
    for (Method method : {Method::Auto, Method::RasterNewton, Method::Newton}) {
      SCOPED_TRACE(std::string(name) + " " + to_string(method));
      const Tally t = judge_pixels(scene, scene.solids, method);
      std::printf("%s %s: %ld pixels, %ld hit, %ld ambiguous, %ld wrong (%ld behind a nearer solid)\n", name,
                  to_string(method).c_str(), t.pixels, t.hits, t.ambiguous, t.wrong, t.wrong_solid);
      EXPECT_GT(t.hits, t.pixels / 20);
      EXPECT_EQ(t.wrong, 0);
    }
  }
  // The check can fail: the same auto image judged against the peer of the scene with its
  // second solid moved by 2 % of the scene's size.
  nlohmann::json moved = example("curved-and-faceted");
  moved["image"]["width"] = 96;
  moved["image"]["height"] = 72;
  const Scene scene = parse_scene(moved);
  for (auto& [point, xyz] : moved["solids"][1]["points"].items()) xyz[0] = xyz[0].get<double>() + 0.16;
  const Tally broken = judge_pixels(scene, parse_scene(moved).solids, Method::Auto);
  std::printf("moved solid: %ld wrong of %ld pixels\n", broken.wrong, broken.pixels);
  EXPECT_GT(broken.wrong, 20);
}

}  // namespace
}  // namespace tpps::peer
