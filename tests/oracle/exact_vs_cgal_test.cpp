// The oracle's clipping against CGAL's own intersection(Segment_3, Tetrahedron_3), both in
// exact rationals, on random tetrahedra: the intervals must be identical.
#include <CGAL/Simple_cartesian.h>
#include <CGAL/gmpxx.h>
#include <CGAL/intersections.h>

#include <gtest/gtest.h>

#include "renderer/oracle/exact_clip.h"
#include "test_solids.h"

namespace tpps {
namespace {

using K = CGAL::Simple_cartesian<mpq_class>;

K::Point_3 cgal(const glm::dvec3& p) { return {p.x, p.y, p.z}; }

// t of point x on p→q, exactly.
mpq_class t_of(const K::Point_3& x, const K::Point_3& p, const K::Point_3& q) {
  const K::Vector_3 d = q - p;
  return ((x - p) * d) / (d * d);
}

TEST(ExactVsCgal, RandomTetrahedraAgreeWithSegmentTetrahedronIntersection) {
  std::mt19937_64 rng(7);
  int hits = 0, touching = 0, total = 0;
  for (int solid = 0; solid < 40; ++solid) {
    glm::dvec3 a, b, c, d;
    do {
      a = testing::dyadic_point(rng), b = testing::dyadic_point(rng), c = testing::dyadic_point(rng),
      d = testing::dyadic_point(rng);
    } while (std::abs(glm::dot(b - a, glm::cross(c - a, d - a))) < 1.0);
    const oracle::SegmentClipper clipper(
        oracle::build_exact_polytope(testing::preset_solid("tetrahedron", a, b, c, d), "solid"));
    const K::Tetrahedron_3 tet(cgal(a), cgal(b), cgal(c), cgal(d));
    for (int i = 0; i < 50; ++i) {
      glm::dvec3 p = testing::dyadic_point(rng) * 2.0, q = testing::dyadic_point(rng) * 2.0;
      if (i % 5 == 0) q = 2.0 * (i % 10 == 0 ? a : (b + c) * 0.5) - p;  // through a vertex / an edge
      const oracle::ExactClip mine = clipper.clip(p, q);
      const auto theirs = CGAL::intersection(K::Segment_3(cgal(p), cgal(q)), tet);
      ++total;
      ASSERT_EQ(mine.hit, bool(theirs)) << "solid " << solid << " segment " << i;
      if (!theirs) continue;
      ++hits;
      mpq_class t0, t1;
      if (const K::Point_3* x = boost::get<K::Point_3>(&*theirs)) {
        t0 = t1 = t_of(*x, cgal(p), cgal(q));
        ++touching;
      } else {
        const K::Segment_3& s = boost::get<K::Segment_3>(*theirs);
        t0 = t_of(s.source(), cgal(p), cgal(q));
        t1 = t_of(s.target(), cgal(p), cgal(q));
        if (t1 < t0) std::swap(t0, t1);
      }
      EXPECT_EQ(mine.t_in, t0);
      EXPECT_EQ(mine.t_out, t1);
    }
  }
  EXPECT_EQ(total, 2000);
  EXPECT_GT(hits, 200);     // the sample really exercises hits
  EXPECT_GT(touching, 10);  // ... and touching (vertex) cases
}

}  // namespace
}  // namespace tpps
