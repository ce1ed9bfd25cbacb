// The peer itself: against the exact oracle on faceted solids (segments that start inside
// included), against the curvilinear reference on curved ones (and on a short chord across a
// curved corner that the tessellation alone misses), and the judge on a broken
// input (a deliberately shifted solid must come out wrong, not ambiguous).
#include <cmath>
#include <random>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "renderer/resolve/resolved_scene.h"
#include "renderer/accuracy/trace.h"
#include "renderer/geometry/camera.h"
#include "renderer/oracle/exact.h"
#include "renderer/peer/embree_peer.h"
#include "renderer/peer/peer_judge.h"
#include "renderer/peer/peer_scenes.h"
#include "renderer/reference/curved_reference.h"
#include "renderer/scene/scene_json.h"

namespace tpps::peer {
namespace {

// Segments with endpoints in the scene's box: inside and outside.
long expect_matches(const PeerScene& ps, const std::vector<SegmentHit>& ref, double rel_tol) {
  const EmbreePeer peer(ps.scene.solids[0]);
  long compared = 0, hits = 0, starts_inside = 0;
  for (std::size_t i = 0; i < ps.segments.size(); ++i) {
    const Segment& s = ps.segments[i];
    const double tau = 1e-6 * peer.mesh().diameter;
    const Summary a = summarize(peer.trace(s), s, tau), b = summarize(ref[i], s, tau);
    const double tol = rel_tol * peer.mesh().diameter / glm::length(s.q - s.p);
    ++compared;
    hits += a.hit;
    starts_inside += a.hit && a.t_in == 0.0;
    EXPECT_EQ(a.hit, b.hit) << ps.family << " segment " << i;
    if (a.hit && b.hit) {
      EXPECT_NEAR(a.t_in, b.t_in, tol) << ps.family << " segment " << i;
      EXPECT_NEAR(a.t_out, b.t_out, tol) << ps.family << " segment " << i;
    }
  }
  EXPECT_GT(hits, compared / 20) << ps.family;
  return starts_inside;
}

// True when x has at most 24 significant bits (no float conversion: the compiler cannot fold it).
bool is_float(double x) {
  int e;
  const double m = std::ldexp(std::frexp(x, &e), 24);
  return m == std::trunc(m);
}

TEST(FloatRounding, EveryCoordinateOfASegmentIsAFloat) {
  // The peer traces the segments the GPU receives; GCC 12.2 -O2 once left Q.y, Q.z unrounded.
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-2e4, 2e4);
  for (int i = 0; i < 1000; ++i) {
    const Segment s = float_rounded(Segment{{u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}});
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(is_float(s.p[k])) << s.p[k];
      EXPECT_TRUE(is_float(s.q[k])) << s.q[k];
    }
  }
}

TEST(EmbreePeer, AgreesWithTheExactOracleOnFacetedSolids) {
  std::mt19937_64 rng(3);
  long starts_inside = 0;
  for (const char* family : {"tetrahedron", "prism", "pyramid", "parallelepiped", "thin"}) {
    const PeerScene ps = random_peer_scene(family, rng, 1, 400);
    ASSERT_TRUE(ps.faceted) << family;
    starts_inside += expect_matches(ps, exact_intersect(ps.scene.solids[0], ps.segments), 1e-12);
  }
  EXPECT_GT(starts_inside, 20);
}

TEST(EmbreePeer, AgreesWithTheCurvilinearReferenceOnCurvedSolids) {
  std::mt19937_64 rng(4);
  long starts_inside = 0;
  for (const char* family : {"cylinder-sector", "sphere-shell", "sphere-sector", "annulus-sector", "hexahedron"}) {
    const PeerScene ps = random_peer_scene(family, rng, 1, 300);
    ASSERT_FALSE(ps.faceted) << family;
    starts_inside += expect_matches(ps, reference_intersect(ps.scene.solids[0], ps.segments), 1e-8);
  }
  EXPECT_GT(starts_inside, 20);
}

TEST(EmbreePeer, FindsAShortChordAcrossACurvedCorner) {
  // A pixel ray of the peer bench (seed 1) that cuts a corner of an annular sector: a chord
  // 8.3e-5 long (4 tau) that every GLSL method and the curvilinear reference find. The peer
  // polished both crossings onto the true faces but merged them as one crossing through a
  // shared edge (a touch), because they lay within twice its chord tolerance (3.4e-5, the
  // window for mesh t's); polished crossings now merge only within 1e-7 of the scale.
  const Solid solid = parse_solid(nlohmann::json::parse(R"json({"points": {"O": [0.25, 2.25, 0.25],
      "X": [-1.1613253355026245, 1.004433035850525, 0.610899806022644],
      "Y": [0.6971641182899475, 2.005790948867798, 1.1558338403701782],
      "Z": [-0.24401290714740753, 2.933833360671997, 0.6782277822494507]},
      "weights": {"X": "(1+v)*cos(u*pi/2)", "Y": "(1+v)*sin(u*pi/2)", "Z": "w"}})json"),
                                  "solid", 0);
  const Segment s{{1.54174805, 3.25622463, 2.35348177}, {-0.905584991, -1.47657812, -0.783970475}};
  const EmbreePeer peer(solid);
  const PeerAnswer a = peer.trace(s);
  const SegmentHit ref = reference_intersect(solid, {s})[0];
  ASSERT_TRUE(ref.hit);
  ASSERT_EQ(a.intervals.size(), 1u);
  EXPECT_EQ(a.defects, 0);
  EXPECT_NEAR(a.intervals[0].first, ref.t_in, 1e-9);
  EXPECT_NEAR(a.intervals[0].second, ref.t_out, 1e-9);
  EXPECT_GT((ref.t_out - ref.t_in) * glm::length(s.q - s.p), 4e-5);
}

TEST(EmbreePeer, FindsEveryIntervalOfANonConvexSolid) {
  std::mt19937_64 rng(5);
  const PeerScene ps = random_peer_scene("annulus-sector", rng, 1, 400);
  const EmbreePeer peer(ps.scene.solids[0]);
  const auto ref = reference_intersect(ps.scene.solids[0], ps.segments);
  long two = 0;
  for (std::size_t i = 0; i < ps.segments.size(); ++i) {
    const PeerAnswer a = peer.trace(ps.segments[i]);
    EXPECT_EQ(a.defects, 0);
    if (a.intervals.size() == 2 && ref[i].intervals.size() == 2) ++two;
  }
  EXPECT_GT(two, 0);  // some segments cross the hole
}

TEST(PeerJudge, ADeliberatelyShiftedSolidIsWrongNotAmbiguous) {
  // The "method" answers for a tetrahedron moved by 1e-3 of its size: the judge must call
  // the mismatches wrong (a check that can fail), and agree with the unshifted truth.
  std::mt19937_64 rng(6);
  const PeerScene ps = random_peer_scene("tetrahedron", rng, 1, 2000);
  Solid shifted = ps.scene.solids[0];
  const EmbreePeer peer(ps.scene.solids[0]);
  for (glm::dvec3& p : shifted.points) p += glm::dvec3(1e-3 * peer.mesh().diameter);
  const auto truth = exact_intersect(ps.scene.solids[0], ps.segments);
  const auto moved = exact_intersect(shifted, ps.segments);
  long wrong = 0, wrong_truth = 0;
  for (std::size_t i = 0; i < ps.segments.size(); ++i) {
    const PeerAnswer base = peer.trace(ps.segments[i]);
    wrong += judge(peer, base, moved[i], ps.segments[i], Method::Newton).verdict == PeerVerdict::Wrong;
    wrong_truth += judge(peer, base, truth[i], ps.segments[i], Method::Newton).verdict == PeerVerdict::Wrong;
  }
  EXPECT_GT(wrong, 100);
  EXPECT_EQ(wrong_truth, 0);
}

TEST(PeerJudge, ATouchEqualsAMissAndAStartInsideIsTIn0) {
  std::mt19937_64 rng(7);
  const PeerScene ps = random_peer_scene("parallelepiped", rng, 1, 1);
  const EmbreePeer peer(ps.scene.solids[0]);
  const glm::dvec3 lo = peer.mesh().lo, hi = peer.mesh().hi, c = 0.5 * (lo + hi);
  const Segment inside{c, c + 1e-3 * (hi - lo)};
  const Summary s = summarize(peer.trace(inside), inside, 1e-9);
  ASSERT_TRUE(s.hit);
  EXPECT_EQ(s.t_in, 0.0);
  EXPECT_EQ(s.t_out, 1.0);
  SegmentHit touch;  // a method that reports a zero-length contact where the peer misses
  touch.hit = true, touch.t_in = touch.t_out = 0.5;
  const Segment away{hi + (hi - lo), hi + 2.0 * (hi - lo)};
  EXPECT_EQ(judge(peer, peer.trace(away), touch, away, Method::Newton).verdict, PeerVerdict::Agree);
  SegmentHit none;  // and a miss for the segment wholly inside is wrong (a hole)
  const PeerComparison c0 = judge(peer, peer.trace(inside), none, inside, Method::Newton);
  EXPECT_EQ(c0.verdict, PeerVerdict::Wrong);
  EXPECT_TRUE(c0.hole);
}

TEST(PeerJudge, AChordOnEitherSideOfTheTouchThresholdIsTheSameAnswer) {
  // A segment through a parallelepiped with the peer's chord L; τ set to 1.02 L, so the peer's
  // chord is a touch (a miss). A method chord widened by 0.02 L at each end is 1.06 L ≥ τ, a
  // hit, with both ends within τ of the peer's: the same answer. A plain miss where τ is
  // 0.98 L (the peer's chord counts) stays a hole.
  std::mt19937_64 rng(11);
  const PeerScene ps = random_peer_scene("parallelepiped", rng, 1, 1);
  const EmbreePeer peer(ps.scene.solids[0]);
  const glm::dvec3 lo = peer.mesh().lo, hi = peer.mesh().hi, c = 0.5 * (lo + hi);
  const Segment s{c - 2.0 * (hi - lo), c + 2.0 * (hi - lo)};
  const PeerAnswer base = peer.trace(s);
  const Summary whole = summarize(base, s, 0.0);
  ASSERT_TRUE(whole.hit);
  const double len = glm::length(s.q - s.p), chord = (whole.t_out - whole.t_in) * len;
  const double tau_per_ulp = depth_tolerance(peer, s, Method::Newton, {1.0, 8.0});
  SegmentHit wider;
  wider.hit = true;
  wider.t_in = whole.t_in - 0.02 * chord / len, wider.t_out = whole.t_out + 0.02 * chord / len;
  const JudgeTolerance just_over{1.02 * chord / tau_per_ulp, 8.0};
  ASSERT_FALSE(summarize(base, s, depth_tolerance(peer, s, Method::Newton, just_over)).hit);  // the peer: a touch
  EXPECT_EQ(judge(peer, base, wider, s, Method::Newton, just_over).verdict, PeerVerdict::Agree);
  const JudgeTolerance just_under{0.98 * chord / tau_per_ulp, 8.0};
  const PeerComparison hole = judge(peer, base, SegmentHit{}, s, Method::Newton, just_under);
  EXPECT_EQ(hole.verdict, PeerVerdict::Wrong);
  EXPECT_TRUE(hole.hole);
  SegmentHit shifted = wider;  // ends 1.5 τ off: wrong though both chords straddle the threshold
  shifted.t_in += 1.5 * 1.02 * chord / len, shifted.t_out += 1.5 * 1.02 * chord / len;
  EXPECT_EQ(judge(peer, base, shifted, s, Method::Newton, just_over).verdict, PeerVerdict::Wrong);
  // Two touches of the peer at a and b are no chord [a, b]: a method that joins them does not
  // agree outright (the real peer's perturbed answers, whole chords, then call it ambiguous).
  PeerAnswer touches;
  touches.intervals = {{whole.t_in, whole.t_in + 0.1 * chord / len}, {whole.t_out - 0.1 * chord / len, whole.t_out}};
  SegmentHit joined;
  joined.hit = true, joined.t_in = whole.t_in, joined.t_out = whole.t_out;
  const JudgeTolerance fifth{0.5 * chord / tau_per_ulp, 8.0};  // τ = chord / 2: the touches are 0.1 of it
  EXPECT_NE(judge(peer, touches, joined, s, Method::Newton, fifth).verdict, PeerVerdict::Agree);
}

}  // namespace
}  // namespace tpps::peer

namespace tpps::peer {
namespace {

TEST(EmbreePeer, NoParityDefectOnAnyFamily) {
  // Entries and exits must alternate along every ray (pixel rays and segments of every
  // family): two entries in a row would mean a crossing was lost or counted twice.
  std::mt19937_64 rng(8);
  for (const std::string& family : peer_families()) {
    const PeerScene ps = random_peer_scene(family, rng, 16, 200);
    const EmbreePeer peer(ps.scene.solids[0]);
    const ResolvedCamera cam = resolve_scene(ps.scene).camera;
    std::vector<Segment> rays = ps.segments;
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) rays.push_back(float_rounded(pixel_segment(cam, x, y)));
    int defects = 0;
    for (const Segment& s : rays) {
      const PeerAnswer a = peer.trace(s);
      if (a.defects && defects < 3 && family != "vertex-graze")
        ADD_FAILURE() << family << ": P=(" << s.p.x << ", " << s.p.y << ", " << s.p.z << ") Q=(" << s.q.x << ", "
                      << s.q.y << ", " << s.q.z << ") crossings " << a.crossings;
      defects += a.defects;
    }
    // Only rays within float32 reach of a vertex may leave a lone crossing (the judge then
    // decides by the perturbed rays alone).
    if (family == "vertex-graze")
      EXPECT_LT(defects, 100) << family;
    else
      EXPECT_EQ(defects, 0) << family;
  }
}

}  // namespace
}  // namespace tpps::peer
