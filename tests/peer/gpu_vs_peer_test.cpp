// Seeded random-scene property test: every GLSL ray-casting method against the Embree peer
// (renderer/peer), on pixel rays of random cameras (api.md) and random segments, over every
// scene family of peer_scenes.h. Wrong answers (peer_judge.h: outside the perturbation band)
// are held to the recorded counts: 0 where a method passes today, the count measured at the
// time of writing for the pairs that fail (`// known failure, issue 15`) so the test is a
// regression guard that can only go down. Set TPPS_PEER_WRONG=1 to print every wrong case
// (P, Q, method, family, both answers, the scene as a render request).
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "renderer/peer/peer_run.h"

namespace tpps::peer {
namespace {

RenderDevice& device() {
  static RenderDevice d({});
  return d;
}

using Key = std::pair<std::string, Method>;

// Recorded wrong counts (seed 15, one scene per family, 16×16 pixels + 48 segments; every
// wrong case printed with TPPS_PEER_WRONG=1 was also confirmed by the curvilinear reference).
// Pairs not listed must be 0. What they are, after the newton fixes of issue 15 (inside tests
// at segment ends, collapsed-face roots; before them newton/auto also missed segments wholly
// inside, wrote t_in = 0 on the shell with the eye outside, reported false "ends inside" and
// hits 1-4 ulps outside a vertex — now 0 on the cylinder sector, far, huge and vertex-graze),
// and the fixes for missed crossings (before them: newton 1 on the annulus, a root missed where
// a face collapses; march and auto 1 depth on the sphere sector, an "ends inside" decided at a
// point between instead of at the end):
// Until the exit pass retried a polish that converged to the face's other crossing from the
// mirrored seed, raster-newton (and so auto) had one pixel on the shell whose ray enters
// through face u=1 at w = 0.991 and leaves through the outer sphere 0.024 later: no fragment of
// face w=1 at that pixel polished to the exit, so the chord was a touch.
// - newton-fd: segments that end inside miss (the paper's single root), pixel holes on every
//   curved solid, and tiny solids (its absolute Δ = 1e-3).
const std::map<Key, long>& recorded() {
  static const std::map<Key, long> r = {
      {{"annulus-sector", Method::NewtonFd}, 16},  // known failure, issue 15: holes 15 spurious 0 depth 1
      {{"cylinder-sector", Method::NewtonFd}, 98},  // known failure, issue 15: holes 98 spurious 0 depth 0
      {{"far", Method::NewtonFd}, 43},  // known failure, issue 15: holes 43 spurious 0 depth 0
      {{"hexahedron", Method::NewtonFd}, 5},  // known failure, issue 15: holes 5 spurious 0 depth 0
      {{"huge", Method::NewtonFd}, 38},  // known failure, issue 15: holes 38 spurious 0 depth 0
      {{"parallelepiped", Method::NewtonFd}, 8},  // known failure, issue 15: holes 8 spurious 0 depth 0
      {{"prism", Method::NewtonFd}, 5},  // known failure, issue 15: holes 5 spurious 0 depth 0
      {{"pyramid", Method::NewtonFd}, 3},  // known failure, issue 15: holes 3 spurious 0 depth 0
      {{"sphere-sector", Method::NewtonFd}, 167},  // known failure, issue 15: holes 167 spurious 0 depth 0
      {{"sphere-shell", Method::NewtonFd}, 107},  // known failure, issue 15: holes 107 spurious 0 depth 0
      {{"tetrahedron", Method::NewtonFd}, 1},  // known failure, issue 15: holes 1 spurious 0 depth 0
      {{"tiny", Method::NewtonFd}, 113},  // known failure, issue 15: holes 113 spurious 0 depth 0
  };
  return r;
}

TEST(GpuVsPeer, RandomScenesOfEveryFamilyAndMethod) {
  std::mt19937_64 rng(15);
  const bool print = std::getenv("TPPS_PEER_WRONG") != nullptr;
  std::map<Key, MethodTally> tally;
  PeerStats peer;
  long defects = 0;  // outside vertex-graze, where lone crossings are expected (peer_judge.h)
  for (const std::string& family : peer_families()) {
    const PeerScene ps = random_peer_scene(family, rng, 16, 48);
    const SceneResult r = run_peer_scene(device(), ps, peer_methods(ps.faceted), print ? 1000 : 0);
    peer.add(r.peer);
    if (family != "vertex-graze") defects += r.peer.defects;
    for (const auto& [m, t] : r.methods) tally[{family, m}].add(t);
    for (const WrongCase& w : r.wrong) std::printf("%s\n", describe(w).c_str());
  }
  std::printf("peer: %ld scenes, %ld rays, %ld triangles, mesh %.2f s, BVH %.2f s, trace %.2f s, %ld unpolished\n",
              peer.scenes, peer.rays, peer.triangles, peer.mesh_seconds, peer.bvh_seconds, peer.trace_seconds,
              peer.unpolished);
  EXPECT_EQ(defects, 0);
  for (const auto& [key, t] : tally) {
    const auto& [family, m] = key;
    SCOPED_TRACE(family + " / " + to_string(m));
    std::printf("%-16s %-10s rays %5ld agree %5ld ambiguous %3ld wrong %3ld (holes %ld spurious %ld depth %ld) "
                "refused %ld max err/tau %.3g gpu %.2f s\n",
                family.c_str(), to_string(m).c_str(), t.rays, t.agree, t.ambiguous, t.wrong, t.holes, t.spurious,
                t.depth, t.refused_scenes, t.max_error_over_tau, t.gpu_seconds);
    EXPECT_EQ(t.refused_scenes, 0);
    EXPECT_EQ(t.non_finite, 0);
    const auto it = recorded().find(key);
    EXPECT_LE(t.wrong, it == recorded().end() ? 0 : it->second);
  }
}

}  // namespace
}  // namespace tpps::peer
