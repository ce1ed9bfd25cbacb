// The paper's worked example, exactly: t ∈ [9/22, 12/19] as rationals, entry on u=0 at
// (v, w) = (1/4, 5/11), exit on u=1 at (4/9, 52/133).
#include <gtest/gtest.h>

#include "renderer/oracle/exact.h"
#include "renderer/oracle/exact_clip.h"
#include "test_solids.h"

namespace tpps {
namespace {

Solid paper_solid() { return testing::preset_solid("tetrahedron", {0, 0, 0}, {3, 5, 0}, {8, 3, 0}, {4, 2, 7}); }

TEST(ExactPaperExample, IntervalIsExactlyNineTwentySecondsToTwelveNineteenths) {
  const oracle::SegmentClipper clipper(oracle::build_exact_polytope(paper_solid(), "solid"));
  const oracle::ExactClip c = clipper.clip({7, 5, 4}, {0, 1, 2});
  ASSERT_TRUE(c.hit);
  EXPECT_EQ(c.t_in, mpq_class(9, 22));
  EXPECT_EQ(c.t_out, mpq_class(12, 19));
  EXPECT_EQ(clipper.polytope().shape.facets[c.facet_in].face, 0);   // u=0
  EXPECT_EQ(clipper.polytope().shape.facets[c.facet_out].face, 1);  // u=1
}

TEST(ExactPaperExample, IntersectReportsFacesAndParameters) {
  const auto hits = exact_intersect(paper_solid(), {{{7, 5, 4}, {0, 1, 2}}});
  ASSERT_EQ(hits.size(), 1u);
  const SegmentHit& h = hits[0];
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.t_in, 9.0 / 22.0);  // nearest double of the exact rational
  EXPECT_EQ(h.t_out, 12.0 / 19.0);
  EXPECT_EQ(h.face_in, 0);
  EXPECT_EQ(h.face_out, 1);
  EXPECT_NEAR(h.uvw_in.x, 0.0, 0.0);
  EXPECT_NEAR(h.uvw_in.y, 1.0 / 4.0, 1e-12);
  EXPECT_NEAR(h.uvw_in.z, 5.0 / 11.0, 1e-12);
  EXPECT_NEAR(h.uvw_out.x, 1.0, 0.0);
  EXPECT_NEAR(h.uvw_out.y, 4.0 / 9.0, 1e-12);
  EXPECT_NEAR(h.uvw_out.z, 52.0 / 133.0, 1e-12);
  EXPECT_EQ(h.iterations, 0);
}

TEST(ExactPaperExample, TouchingIsAHitWithEqualTimes) {
  // From outside straight through vertex D = (4, 2, 7) and out again: touches at t = 1/2.
  const auto hits = exact_intersect(paper_solid(), {{{4, 2, 9}, {4, 2, 5}}, {{4, 12, 7}, {4, -8, 7}}});
  EXPECT_TRUE(hits[0].hit);  // enters at D, inside below: a real interval
  EXPECT_EQ(hits[0].t_in, 0.5);
  ASSERT_TRUE(hits[1].hit);  // horizontal through the apex only
  EXPECT_EQ(hits[1].t_in, 0.5);
  EXPECT_EQ(hits[1].t_out, 0.5);
}

}  // namespace
}  // namespace tpps
