// The strict yardstick (renderer/accuracy/compare.h): a mismatch near an edge is wrong unless
// the exact answer itself changes under float32-sized perturbations of the segment, and a
// touch equals a miss. Each check is shown failing first on an answer that is wrong.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "renderer/accuracy/compare.h"
#include "renderer/oracle/polytope.h"
#include "test_solids.h"

namespace tpps {
namespace {

Solid unit_tetrahedron() {
  return testing::preset_solid("tetrahedron", {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
}

SegmentHit hit(double t_in, double t_out) {
  SegmentHit h;
  h.hit = true;
  h.t_in = t_in;
  h.t_out = t_out;
  h.solid = 0;
  return h;
}

struct Judge {
  Solid solid = unit_tetrahedron();
  Polytope poly = solid_polytope(solid, "s");
  ReferenceFn exact = exact_reference({solid});
  Comparison operator()(const SegmentHit& m, const Segment& s) const {
    return compare_hit(m, exact({s})[0], s, {poly}, {}, exact);
  }
};

TEST(StrictYardstick, FalseEndsInsideNearAVertexIsWrong) {
  // Passes 1e-7 outside the vertex (1, 0, 0) — within ε of it, where the old yardstick
  // called every mismatch ambiguous. The exact answer (a miss) stays a miss under every
  // perturbation, so a hit from t = 0.5 to 1 is wrong.
  const Judge judge;
  const Segment s{{1.0 + 1e-7, -1.0, 0.0}, {1.0 + 1e-7, 1.0, 0.0}};
  EXPECT_FALSE(judge.exact({s})[0].hit);
  const Comparison c = judge(hit(0.5, 1.0), s);
  EXPECT_TRUE(c.spurious);
  EXPECT_EQ(c.verdict, Verdict::Wrong);
  // A miss there agrees.
  EXPECT_EQ(judge(SegmentHit{}, s).verdict, Verdict::Agree);
}

TEST(StrictYardstick, HoleOnAGenericRayIsWrong) {
  const Judge judge;
  const Segment s{{0.2, 0.2, -1.0}, {0.2, 0.2, 2.0}};
  ASSERT_TRUE(judge.exact({s})[0].hit);
  const Comparison c = judge(SegmentHit{}, s);
  EXPECT_TRUE(c.hole);
  EXPECT_EQ(c.verdict, Verdict::Wrong);
}

TEST(StrictYardstick, DecisionFloat32CannotMakeIsAmbiguous) {
  // Runs 1e-9 inside the face y = 0 (beyond float32 resolution of the scene): a nearby
  // segment misses and a tilted one enters the face's half-space anywhere along it, so a
  // miss or a later entry is ambiguous — but an exit beyond the tetrahedron's far face is not.
  const Judge judge;
  const Segment s{{0.2, 1e-9, -1.0}, {0.2, 1e-9, 2.0}};
  const SegmentHit exact = judge.exact({s})[0];
  ASSERT_TRUE(exact.hit);
  EXPECT_EQ(judge(SegmentHit{}, s).verdict, Verdict::Ambiguous);
  EXPECT_EQ(judge(exact, s).verdict, Verdict::Agree);
  EXPECT_EQ(judge(hit(exact.t_in + 0.1, exact.t_out), s).verdict, Verdict::Ambiguous);
  EXPECT_EQ(judge(hit(exact.t_in, exact.t_out + 0.1), s).verdict, Verdict::Wrong);
}

TEST(StrictYardstick, AnExitAnywhereAlongAFacePlaneIsAmbiguous) {
  // The same segment 1e-9 inside the face y = 0: tilted, it leaves the face's half-space
  // anywhere, also just after its entry — between the tilts' 1/64 grid, whose nearest tilt
  // there already misses (a face-plane segment of `tpps stability --seed 2`: planes exited a
  // pyramid at 0.4 where the grid's nearest hit left at 0.406). The method's own crossings are
  // tilted to; an exit beyond the far face stays wrong.
  const Judge judge;
  const Segment s{{0.2, 1e-9, -1.0}, {0.2, 1e-9, 2.0}};
  const SegmentHit exact = judge.exact({s})[0];
  ASSERT_TRUE(exact.hit);
  EXPECT_EQ(judge(hit(exact.t_in, exact.t_in + 0.004), s).verdict, Verdict::Ambiguous);
  EXPECT_EQ(judge(hit(exact.t_out - 0.004, exact.t_out), s).verdict, Verdict::Ambiguous);
  EXPECT_EQ(judge(hit(exact.t_in, exact.t_out + 0.004), s).verdict, Verdict::Wrong);
  // Without the method's crossings among the tilts, the first is wrong (the check can fail).
  const auto grid_only = [&](const std::vector<Segment>& segs) {
    std::vector<SegmentHit> out = judge.exact(segs);
    if (segs.size() > 404) out.resize(404);  // the extra tilts come last: drop their answers
    return out;
  };
  EXPECT_EQ(compare_hit(hit(exact.t_in, exact.t_in + 0.004), exact, s, {judge.poly}, {}, grid_only).verdict,
            Verdict::Wrong);
}

TEST(StrictYardstick, TouchEqualsMiss) {
  // Through the vertex (0, 0, 1) only: the exact chord has length 0.
  const Judge judge;
  const Segment s{{-1.0, -1.0, 1.0}, {1.0, 1.0, 1.0}};
  EXPECT_EQ(judge(SegmentHit{}, s).verdict, Verdict::Agree);
  EXPECT_EQ(judge(hit(0.5, 0.5), s).verdict, Verdict::Agree);
  EXPECT_EQ(judge(hit(0.5, 0.75), s).verdict, Verdict::Wrong);  // a chord where there is none
}

TEST(StrictYardstick, PerturbedSegmentsMoveByEpsilon) {
  const Segment s{{0, 0, 0}, {1, 0, 0}};
  const auto nearby = perturbed_segments(s, 1e-3, {0.3, 1.0});
  EXPECT_EQ(nearby.size(), 410u);  // t = 1 is no crossing inside the segment
  for (const Segment& n : nearby) {
    EXPECT_LE(glm::length(n.p - s.p), 1e-3 * (1 + 1e-12));
    EXPECT_LE(glm::length(n.q - s.q), 1e-3 * (1 + 1e-12));
    EXPECT_GT(glm::length(n.p - s.p) + glm::length(n.q - s.q), 0.0);
  }
}

}  // namespace
}  // namespace tpps
