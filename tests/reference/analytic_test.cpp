// The curvilinear reference against closed-form answers: the paper's tetrahedron, cubes,
// a quarter cylinder, a quarter annulus (two intervals), a sphere sector, a hexahedron with
// a non-planar bilinear top; segments starting inside; tangent rays.
#include <cmath>
#include <random>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "renderer/geometry/solid_facts.h"
#include "renderer/reference/curved_reference.h"
#include "renderer/reference/reference_detail.h"
#include "tests/reference/reference_solids.h"

namespace tpps {
namespace {

using reference::ReferenceOptions;
using namespace reference_testing;

SegmentHit one(const Solid& s, glm::dvec3 p, glm::dvec3 q, const ReferenceOptions& o = {}) {
  return reference_intersect(s, {Segment{p, q}}, o)[0];
}

ReferenceOptions general() {
  ReferenceOptions o;
  o.force_general = true;
  return o;
}

Solid paper_tetrahedron() {
  return preset("tetrahedron", {{0, 0, 0}, {3, 5, 0}, {8, 3, 0}, {4, 2, 7}});
}

TEST(ReferencePaper, TetrahedronExampleExact) {
  const Solid s = paper_tetrahedron();
  for (const ReferenceOptions& o : {ReferenceOptions{}, general()}) {
    const SegmentHit h = one(s, {7, 5, 4}, {0, 1, 2}, o);
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.t_in, 9.0 / 22.0, 1e-12);
    EXPECT_NEAR(h.t_out, 12.0 / 19.0, 1e-12);
    ASSERT_EQ(h.intervals.size(), 1u);
    EXPECT_EQ(h.face_in, 0);
    EXPECT_EQ(h.face_out, 1);
    EXPECT_NEAR(h.uvw_in.x, 0.0, 1e-12);
    EXPECT_NEAR(h.uvw_in.y, 0.25, 1e-12);
    EXPECT_NEAR(h.uvw_in.z, 5.0 / 11.0, 1e-12);
    EXPECT_NEAR(h.uvw_out.y, 4.0 / 9.0, 1e-12);
    EXPECT_NEAR(h.uvw_out.z, 52.0 / 133.0, 1e-12);
    // Entry normal: that of the plane B C D (face u = 0), against the ray.
    const glm::dvec3 b(3, 5, 0), c(8, 3, 0), d(4, 2, 7);
    EXPECT_NEAR(glm::length(h.normal), 1.0, 1e-12);
    EXPECT_NEAR(glm::dot(h.normal, c - b), 0.0, 1e-12);
    EXPECT_NEAR(glm::dot(h.normal, d - b), 0.0, 1e-12);
    EXPECT_LT(glm::dot(h.normal, glm::dvec3(0, 1, 2) - glm::dvec3(7, 5, 4)), 0.0);
  }
}

TEST(ReferencePaper, TetrahedronFaceKinds) {
  const Solid s = paper_tetrahedron();
  reference::detail::SolidEval e(s);
  const double scale = reference::detail::solid_scale(s);
  reference::detail::FaceSet faces(e, {}, scale);
  EXPECT_TRUE(faces.degenerate(2));  // v=0: the edge BD
  EXPECT_TRUE(faces.degenerate(5));  // w=1: the point D
  for (int f : {0, 1, 3, 4}) EXPECT_TRUE(faces.bilinear(f)) << f;
}

Solid unit_cube() { return preset("parallelepiped", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}); }

TEST(ReferenceCube, ThroughMissInsideCorner) {
  for (const ReferenceOptions& o : {ReferenceOptions{}, general()}) {
    const Solid s = unit_cube();
    SegmentHit h = one(s, {-1, 0.3, 0.4}, {2, 0.3, 0.4}, o);
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.t_in, 1.0 / 3.0, 1e-13);
    EXPECT_NEAR(h.t_out, 2.0 / 3.0, 1e-13);
    EXPECT_EQ(h.face_in, 0);
    EXPECT_EQ(h.face_out, 1);
    EXPECT_NEAR(h.normal.x, -1.0, 1e-12);

    EXPECT_FALSE(one(s, {-1, 1.3, 0.4}, {2, 1.3, 0.4}, o).hit);
    EXPECT_FALSE(one(s, {-1, 0.5, 0.5}, {-0.1, 0.5, 0.5}, o).hit);  // stops short

    h = one(s, {0.5, 0.5, 0.5}, {0.5, 0.5, 3.0}, o);  // starts inside
    ASSERT_TRUE(h.hit);
    EXPECT_EQ(h.t_in, 0.0);
    EXPECT_NEAR(h.t_out, 0.2, 1e-13);
    EXPECT_EQ(h.face_in, -1);
    EXPECT_EQ(h.face_out, 5);
    EXPECT_NEAR(h.uvw_in.x, 0.5, 1e-9);

    h = one(s, {0.2, 0.3, 0.4}, {0.7, 0.6, 0.5}, o);  // entirely inside
    ASSERT_TRUE(h.hit);
    EXPECT_EQ(h.t_in, 0.0);
    EXPECT_EQ(h.t_out, 1.0);

    h = one(s, {-1, -1, -1}, {2, 2, 2}, o);  // through two corners
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.t_in, 1.0 / 3.0, 1e-12);
    EXPECT_NEAR(h.t_out, 2.0 / 3.0, 1e-12);
    ASSERT_EQ(h.intervals.size(), 1u);

    h = one(s, {-1, 0.5, 1.0}, {2, 0.5, 1.0}, o);  // in the plane of the top face
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.t_in, 1.0 / 3.0, 1e-12);
    EXPECT_NEAR(h.t_out, 2.0 / 3.0, 1e-12);

    h = one(s, {-1, 3, 0.5}, {2, 0, 0.5}, o);  // touches the edge x = y = 1
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.t_in, 2.0 / 3.0, 1e-12);
    EXPECT_NEAR(h.t_out, h.t_in, 1e-12);
  }
}

// Analytic clipping of P + t·D against x ≥ 0, y ≥ 0, z ∈ [z0, z1], x² + y² ≤ r² (and
// |X|² ≤ r² when ball); returns false when empty.
bool clip_convex(const glm::dvec3& p, const glm::dvec3& d, double r, double z0, double z1, bool ball,
                 double& lo, double& hi) {
  lo = 0.0;
  hi = 1.0;
  auto lin = [&](double a, double b) {  // a + b t ≥ 0
    if (b == 0.0) {
      if (a < 0.0) lo = 2.0, hi = -1.0;
      return;
    }
    const double t = -a / b;
    if (b > 0) lo = std::max(lo, t); else hi = std::min(hi, t);
  };
  lin(p.x, d.x);
  lin(p.y, d.y);
  if (!ball) {
    lin(p.z - z0, d.z);
    lin(z1 - p.z, -d.z);
  } else {
    lin(p.z, d.z);
  }
  const glm::dvec3 pp = ball ? p : glm::dvec3(p.x, p.y, 0), dd = ball ? d : glm::dvec3(d.x, d.y, 0);
  const double qa = glm::dot(dd, dd), qb = 2 * glm::dot(pp, dd), qc = glm::dot(pp, pp) - r * r;
  if (qa == 0.0) {
    if (qc > 0) return false;
  } else {
    const double disc = qb * qb - 4 * qa * qc;
    if (disc < 0) return false;
    lo = std::max(lo, (-qb - std::sqrt(disc)) / (2 * qa));
    hi = std::min(hi, (-qb + std::sqrt(disc)) / (2 * qa));
  }
  return lo <= hi;
}

TEST(ReferenceCylinder, ClosedFormRays) {
  const Solid s = quarter_cylinder();
  SegmentHit h = one(s, {-1, 1, 1.5}, {3, 1, 1.5});  // x=0 plane, then the circle x = √3
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.t_in, 0.25, 1e-12);
  EXPECT_NEAR(h.t_out, (std::sqrt(3.0) + 1.0) / 4.0, 1e-12);
  EXPECT_EQ(h.face_in, 1);   // u=1: x = 0
  EXPECT_EQ(h.face_out, 3);  // v=1: the cylinder
  EXPECT_NEAR(h.uvw_out.x, 1.0 / 3.0, 1e-10);  // angle 30°
  EXPECT_NEAR(h.normal.x, -1.0, 1e-12);

  h = one(s, {1, 1, -1}, {1, 1, 4});  // vertical: through both quarter disks (general path)
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.t_in, 0.2, 1e-12);
  EXPECT_NEAR(h.t_out, 0.8, 1e-12);
  EXPECT_EQ(h.face_in, 4);
  EXPECT_EQ(h.face_out, 5);
  EXPECT_NEAR(h.uvw_in.x, 0.5, 1e-10);
  EXPECT_NEAR(h.uvw_in.y, std::sqrt(2.0) / 2.0, 1e-10);
  EXPECT_NEAR(h.normal.z, -1.0, 1e-12);

  h = one(s, {-1, -1, 1}, {3, 3, 1});  // through the axis (the collapsed face v=0)
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.t_in, 0.25, 1e-12);
  EXPECT_NEAR(h.t_out, (std::sqrt(2.0) + 1.0) / 4.0, 1e-12);

  h = one(s, {1.5, 0.5, 0.5}, {1.5, 3.0, 0.5});  // starts inside, leaves through the circle
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.t_in, 0.0);
  EXPECT_EQ(h.face_in, -1);
  EXPECT_NEAR(h.t_out, (std::sqrt(4.0 - 2.25) - 0.5) / 2.5, 1e-12);

  EXPECT_FALSE(one(s, {3, 3, 1}, {1.5, 1.5, 1}).hit);  // stops outside the circle
}

TEST(ReferenceCylinder, TangentRayTouches) {
  const Solid s = quarter_cylinder();
  const double r = std::sqrt(2.0);
  const SegmentHit h = one(s, {r + 1, r - 1, 1}, {r - 1, r + 1, 1});  // touches (√2, √2, 1)
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.t_in, 0.5, 1e-6);
  EXPECT_NEAR(h.t_out, 0.5, 1e-6);
  EXPECT_LE(h.t_out - h.t_in, 1e-6);
  EXPECT_EQ(h.face_in, 3);
  // A hair further out: a miss.
  EXPECT_FALSE(one(s, {r + 1 + 1e-4, r - 1 + 1e-4, 1}, {r - 1 + 1e-4, r + 1 + 1e-4, 1}).hit);
}

TEST(ReferenceCylinder, RandomSegmentsMatchClosedForm) {
  const Solid s = quarter_cylinder();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(-1.0, 3.0), uz(-1.0, 4.0);
  std::vector<Segment> segs;
  for (int i = 0; i < 400; ++i) segs.push_back({{ux(rng), ux(rng), uz(rng)}, {ux(rng), ux(rng), uz(rng)}});
  const auto hits = reference_intersect(s, segs);
  int compared = 0, hits_seen = 0;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    double lo = 0, hi = 0;
    const bool in = clip_convex(segs[i].p, segs[i].q - segs[i].p, 2.0, 0.0, 3.0, false, lo, hi);
    if ((in && hi - lo < 1e-6) || (hits[i].hit && hits[i].t_out - hits[i].t_in < 1e-6)) continue;
    ++compared;
    ASSERT_EQ(hits[i].hit, in) << i;
    if (!in) continue;
    ++hits_seen;
    EXPECT_NEAR(hits[i].t_in, lo, 1e-10) << i;
    EXPECT_NEAR(hits[i].t_out, hi, 1e-10) << i;
    EXPECT_EQ(hits[i].intervals.size(), 1u) << i;
  }
  EXPECT_GT(compared, 390);
  EXPECT_GT(hits_seen, 80);
}

TEST(ReferenceCylinder, RayAlongARulingOfTheSurface) {
  const Solid s = quarter_cylinder();
  const double r = std::sqrt(2.0);
  const SegmentHit h = one(s, {r, r, -1}, {r, r, 4});  // lies in the surface x² + y² = 4
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.t_in, 0.2, 1e-9);
  EXPECT_NEAR(h.t_out, 0.8, 1e-9);
}

TEST(ReferenceWavy, SeveralRootsOnOneFace) {
  // M = (u, v, w·(1 + 0.3 sin 4πu)): the top face w=1 is a wave with two crests.
  const Solid s = weights_solid({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                                {"u", "v", "w*(1+0.3*sin(4*pi*u))"});
  const SegmentHit h = one(s, {-1, 0.5, 1.1}, {2, 0.5, 1.1});  // x = −1 + 3t
  ASSERT_TRUE(h.hit);
  ASSERT_EQ(h.intervals.size(), 2u);
  const double a = std::asin(1.0 / 3.0), pi = std::acos(-1.0);
  for (int k = 0; k < 2; ++k) {
    const double x0 = (a + 2 * pi * k) / (4 * pi), x1 = (pi - a + 2 * pi * k) / (4 * pi);
    EXPECT_NEAR(h.intervals[k].first, (x0 + 1) / 3, 1e-12) << k;
    EXPECT_NEAR(h.intervals[k].second, (x1 + 1) / 3, 1e-12) << k;
  }
  EXPECT_EQ(h.face_in, 5);
  EXPECT_EQ(h.face_out, 5);
  // Just under the crest height 1.3: still two short intervals; just over: a miss.
  EXPECT_EQ(one(s, {-1, 0.5, 1.299}, {2, 0.5, 1.299}).intervals.size(), 2u);
  EXPECT_FALSE(one(s, {-1, 0.5, 1.301}, {2, 0.5, 1.301}).hit);
}

TEST(ReferenceAnnulus, TwoIntervals) {
  const Solid s = quarter_annulus();
  const SegmentHit h = one(s, {-0.5, 1.7, 0.5}, {1.7, -0.5, 0.5});
  ASSERT_TRUE(h.hit);
  ASSERT_EQ(h.intervals.size(), 2u);
  const double x1 = (1.2 - std::sqrt(0.56)) / 2, x2 = (1.2 + std::sqrt(0.56)) / 2;
  EXPECT_NEAR(h.intervals[0].first, 0.5 / 2.2, 1e-12);
  EXPECT_NEAR(h.intervals[0].second, (x1 + 0.5) / 2.2, 1e-12);
  EXPECT_NEAR(h.intervals[1].first, (x2 + 0.5) / 2.2, 1e-12);
  EXPECT_NEAR(h.intervals[1].second, 1.7 / 2.2, 1e-12);
  EXPECT_EQ(h.t_in, h.intervals[0].first);
  EXPECT_EQ(h.t_out, h.intervals[1].second);
  EXPECT_EQ(h.face_in, 1);   // u=1: x = 0
  EXPECT_EQ(h.face_out, 0);  // u=0: y = 0
}

TEST(ReferenceAnnulus, RandomSegmentsMatchClosedForm) {
  const Solid s = quarter_annulus();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(-0.5, 2.5), uz(-0.5, 1.5);
  std::vector<Segment> segs;
  for (int i = 0; i < 400; ++i) segs.push_back({{ux(rng), ux(rng), uz(rng)}, {ux(rng), ux(rng), uz(rng)}});
  // Chords across the hole, mostly two intervals.
  std::uniform_real_distribution<double> ua(0.8, 2.0), uh(0.0, 1.0);
  for (int i = 0; i < 200; ++i) segs.push_back({{-0.5, ua(rng), uh(rng)}, {ua(rng), -0.5, uh(rng)}});
  const auto hits = reference_intersect(s, segs);
  int compared = 0, two = 0;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const glm::dvec3 p = segs[i].p, d = segs[i].q - segs[i].p;
    double lo = 0, hi = 0;
    std::vector<std::pair<double, double>> expect;
    if (clip_convex(p, d, 2.0, 0.0, 1.0, false, lo, hi)) {
      // Minus the open inner disk r < 1.
      const double qa = d.x * d.x + d.y * d.y, qb = 2 * (p.x * d.x + p.y * d.y), qc = p.x * p.x + p.y * p.y - 1;
      const double disc = qb * qb - 4 * qa * qc;
      if (qa > 0 && disc > 0) {
        const double c = (-qb - std::sqrt(disc)) / (2 * qa), e = (-qb + std::sqrt(disc)) / (2 * qa);
        if (c > lo) expect.push_back({lo, std::min(c, hi)});
        if (e < hi) expect.push_back({std::max(e, lo), hi});
      } else {
        expect.push_back({lo, hi});
      }
    }
    bool tiny = false;
    for (const auto& iv : expect) tiny |= iv.second - iv.first < 1e-6;
    for (const auto& iv : hits[i].intervals) tiny |= iv.second - iv.first < 1e-6;
    if (tiny) continue;
    ++compared;
    ASSERT_EQ(hits[i].intervals.size(), expect.size()) << i;
    two += expect.size() == 2;
    for (std::size_t k = 0; k < expect.size(); ++k) {
      EXPECT_NEAR(hits[i].intervals[k].first, expect[k].first, 1e-10) << i;
      EXPECT_NEAR(hits[i].intervals[k].second, expect[k].second, 1e-10) << i;
    }
  }
  EXPECT_GT(compared, 570);
  EXPECT_GT(two, 30);
}

TEST(ReferenceSphere, ClosedFormRays) {
  const Solid s = sphere_sector();
  SegmentHit h = one(s, {-1, 0.5, 0.5}, {3, 0.5, 0.5});
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.t_in, 0.25, 1e-12);
  EXPECT_NEAR(h.t_out, (std::sqrt(3.5) + 1.0) / 4.0, 1e-12);
  EXPECT_EQ(h.face_in, 1);   // u=1: x = 0
  EXPECT_EQ(h.face_out, 3);  // v=1: the sphere
  EXPECT_NEAR(glm::length(h.normal), 1.0, 1e-12);

  h = one(s, {-1, -1, -1}, {2, 2, 2});  // through the centre (the collapsed face v=0)
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.t_in, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(h.t_out, (1.0 + 2.0 / std::sqrt(3.0)) / 3.0, 1e-12);

  h = one(s, {0.5, 0.5, 3}, {0.5, 0.5, -1});  // down through the sphere and the z=0 quarter disk
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.t_in, (3.0 - std::sqrt(3.5)) / 4.0, 1e-12);
  EXPECT_NEAR(h.t_out, 0.75, 1e-12);
  EXPECT_EQ(h.face_in, 3);
  EXPECT_EQ(h.face_out, 5);  // w=1: z = 0
  // Entry normal: the outward sphere normal, against the ray (here it points up: +z).
  const glm::dvec3 entry(0.5, 0.5, std::sqrt(3.5));
  EXPECT_NEAR(glm::dot(h.normal, entry / 2.0), 1.0, 1e-10);

  // Tangent to the sphere at (√2, √2, 0)·(1/√2)·... : the point 2·(1,1,1)/√3, direction (1,−1,0).
  const glm::dvec3 c = 2.0 * glm::dvec3(1, 1, 1) / std::sqrt(3.0), t(1, -1, 0);
  h = one(s, c - 0.3 * t, c + 0.3 * t);
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.t_in, 0.5, 1e-6);
  EXPECT_LE(h.t_out - h.t_in, 1e-6);
}

TEST(ReferenceSphere, RandomSegmentsMatchClosedForm) {
  const Solid s = sphere_sector();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(-1.0, 2.5);
  std::vector<Segment> segs;
  for (int i = 0; i < 400; ++i) segs.push_back({{ux(rng), ux(rng), ux(rng)}, {ux(rng), ux(rng), ux(rng)}});
  const auto hits = reference_intersect(s, segs);
  int compared = 0, hits_seen = 0;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    double lo = 0, hi = 0;
    const bool in = clip_convex(segs[i].p, segs[i].q - segs[i].p, 2.0, 0.0, 0.0, true, lo, hi);
    if ((in && hi - lo < 1e-6) || (hits[i].hit && hits[i].t_out - hits[i].t_in < 1e-6)) continue;
    ++compared;
    ASSERT_EQ(hits[i].hit, in) << i;
    if (!in) continue;
    ++hits_seen;
    EXPECT_NEAR(hits[i].t_in, lo, 1e-10) << i;
    EXPECT_NEAR(hits[i].t_out, hi, 1e-10) << i;
  }
  EXPECT_GT(compared, 390);
  EXPECT_GT(hits_seen, 60);
}

TEST(ReferenceHexahedron, BilinearTopClosedForm) {
  const Solid s = hexahedron(1.0, 1.4, 0.7, 1.2);
  reference::detail::SolidEval e(s);
  reference::detail::FaceSet faces(e, {}, reference::detail::solid_scale(s));
  for (int f = 0; f < 6; ++f) EXPECT_TRUE(faces.bilinear(f)) << f;
  const FaceAnalysis fa = solid_facts(s, false).faces;
  EXPECT_FALSE(fa.face_planar[5]);  // the top w=1 is a twisted bilinear patch
  auto h = [](double x, double y) { return (1 - x) * (1 - y) * 1.0 + x * (1 - y) * 1.4 + x * y * 0.7 + (1 - x) * y * 1.2; };
  for (const ReferenceOptions& o : {ReferenceOptions{}, general()}) {
    for (double x : {0.1, 0.5, 0.77})
      for (double y : {0.2, 0.5, 0.9}) {
        const SegmentHit r = one(s, {x, y, -1}, {x, y, 2}, o);
        ASSERT_TRUE(r.hit);
        EXPECT_NEAR(r.t_in, 1.0 / 3.0, 1e-12);
        EXPECT_NEAR(r.t_out, (h(x, y) + 1.0) / 3.0, 1e-12);
        EXPECT_EQ(r.face_out, 5);
        EXPECT_NEAR(r.uvw_out.x, x, 1e-10);
        EXPECT_NEAR(r.uvw_out.y, y, 1e-10);
      }
    // An oblique ray from above: z(t) = h(x(t), y(t)) is a quadratic in t.
    const glm::dvec3 p(-0.2, 0.1, 2.0), q(1.1, 0.95, 0.0), d = q - p;
    const SegmentHit r = one(s, p, q, o);
    ASSERT_TRUE(r.hit);
    EXPECT_EQ(r.face_in, 5);
    // Find the root of h(x(t), y(t)) − z(t) by bisection on [0.2, 0.9] as the analytic check.
    auto g = [&](double t) { glm::dvec3 x = p + t * d; return h(x.x, x.y) - x.z; };
    double a = 0.2, b = 0.9;
    ASSERT_LT(g(a) * g(b), 0.0);
    for (int i = 0; i < 200; ++i) { const double m = 0.5 * (a + b); (g(a) * g(m) <= 0 ? b : a) = m; }
    EXPECT_NEAR(r.t_in, 0.5 * (a + b), 1e-12);
  }
}

}  // namespace
}  // namespace tpps
