// The curvilinear reference against itself: the bilinear closed form vs the general path on
// random segments, thread-count determinism, scenes of several solids, throughput.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "renderer/reference/curved_reference.h"
#include "tests/reference/reference_solids.h"

namespace tpps {
namespace {

using reference::ReferenceOptions;
using namespace reference_testing;

std::vector<Segment> random_segments(std::mt19937_64& rng, int n, glm::dvec3 lo, glm::dvec3 hi) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto pt = [&] { return lo + (hi - lo) * glm::dvec3(u(rng), u(rng), u(rng)); };
  std::vector<Segment> s;
  for (int i = 0; i < n; ++i) s.push_back({pt(), pt()});
  return s;
}

/// Closed form vs general path: same hit/miss and intervals to 1e-9 (segments whose
/// intervals are shorter than 1e-6 — grazing contacts — are skipped).
void expect_paths_agree(const Solid& s, const std::vector<Segment>& segs, int min_hits) {
  ReferenceOptions general;
  general.force_general = true;
  const auto a = reference_intersect(s, segs), b = reference_intersect(s, segs, general);
  int hits = 0;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    bool tiny = false;
    for (const auto* h : {&a[i], &b[i]})
      for (const auto& iv : h->intervals) tiny |= iv.second - iv.first < 1e-6;
    if (tiny) continue;
    ASSERT_EQ(a[i].hit, b[i].hit) << i;
    ASSERT_EQ(a[i].intervals.size(), b[i].intervals.size()) << i;
    for (std::size_t k = 0; k < a[i].intervals.size(); ++k) {
      EXPECT_NEAR(a[i].intervals[k].first, b[i].intervals[k].first, 1e-9) << i;
      EXPECT_NEAR(a[i].intervals[k].second, b[i].intervals[k].second, 1e-9) << i;
    }
    if (a[i].hit) {
      ++hits;
      EXPECT_EQ(a[i].face_in, b[i].face_in) << i;
      EXPECT_EQ(a[i].face_out, b[i].face_out) << i;
      EXPECT_LE(glm::length(a[i].uvw_in - b[i].uvw_in), 1e-6) << i;
      EXPECT_LE(glm::length(a[i].normal - b[i].normal), 1e-6) << i;
    }
  }
  EXPECT_GE(hits, min_hits);
}

TEST(ReferencePaths, TwistedHexahedronClosedFormMatchesGeneral) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> j(-0.2, 0.2);
  std::vector<glm::dvec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (auto& x : p) x += glm::dvec3(j(rng), j(rng), j(rng));
  const Solid s = preset("hexahedron", p);
  expect_paths_agree(s, random_segments(rng, 300, glm::dvec3(-0.5), glm::dvec3(1.5)), 60);
}

TEST(ReferencePaths, PresetsClosedFormMatchesGeneral) {
  std::mt19937_64 rng(4);
  const std::vector<glm::dvec3> pts = {{0, 0, 0}, {3, 5, 0}, {8, 3, 0}, {4, 2, 7}};
  for (const char* name : {"tetrahedron", "prism", "pyramid", "parallelepiped"}) {
    SCOPED_TRACE(name);
    expect_paths_agree(preset(name, pts), random_segments(rng, 150, glm::dvec3(-2), glm::dvec3(12)), 10);
  }
}

TEST(ReferenceDeterminism, ThreadCountDoesNotMatter) {
  std::mt19937_64 rng(9);
  const Solid s = quarter_annulus();
  const auto segs = random_segments(rng, 200, glm::dvec3(-0.5), glm::dvec3(2.5));
  ReferenceOptions one, many;
  one.threads = 1;
  many.threads = 5;
  const auto a = reference_intersect(s, segs, one), b = reference_intersect(s, segs, many);
  for (std::size_t i = 0; i < segs.size(); ++i) {
    ASSERT_EQ(a[i].hit, b[i].hit);
    ASSERT_EQ(a[i].intervals, b[i].intervals);
    ASSERT_EQ(a[i].face_in, b[i].face_in);
    ASSERT_EQ(a[i].uvw_in, b[i].uvw_in);
    ASSERT_EQ(a[i].normal, b[i].normal);
    ASSERT_EQ(a[i].iterations, b[i].iterations);
  }
}

TEST(ReferenceScene, NearestEntryAcrossSolids) {
  const Solid near_cube = preset("parallelepiped", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
  const Solid far_cyl = quarter_cylinder();  // x, y ∈ [0, 2], z ∈ [0, 3]
  Solid shifted = near_cube;
  for (auto& p : shifted.points) p += glm::dvec3(5, 0, 0);
  const std::vector<Segment> segs = {
      {{-1, 0.5, 0.5}, {9, 0.5, 0.5}},   // cube [0.1, 0.2] first, cylinder behind overlapping
      {{9, 0.5, 0.5}, {-1, 0.5, 0.5}},   // reversed: the shifted cube first
      {{1.2, 1.2, -1}, {1.2, 1.2, 5}},   // only the cylinder
      {{-1, 5, 5}, {9, 5, 5}},           // nothing
  };
  const auto h = reference_intersect_scene({far_cyl, near_cube, shifted}, segs);
  ASSERT_TRUE(h[0].hit);
  EXPECT_EQ(h[0].solid, 0);  // cylinder and cube both enter at x = 0: the lower index
  EXPECT_NEAR(h[0].t_in, 0.1, 1e-12);
  ASSERT_TRUE(h[1].hit);
  EXPECT_EQ(h[1].solid, 2);
  EXPECT_NEAR(h[1].t_in, 0.3, 1e-12);
  ASSERT_TRUE(h[2].hit);
  EXPECT_EQ(h[2].solid, 0);
  EXPECT_NEAR(h[2].t_in, 1.0 / 6.0, 1e-12);
  EXPECT_FALSE(h[3].hit);
  EXPECT_EQ(h[3].solid, -1);
}

TEST(ReferenceThroughput, SegmentsPerSecond) {
  std::mt19937_64 rng(1);
  struct Case {
    const char* name;
    Solid solid;
    glm::dvec3 lo, hi;
  };
  const std::vector<Case> cases = {
      {"tetrahedron", preset("tetrahedron", {{0, 0, 0}, {3, 5, 0}, {8, 3, 0}, {4, 2, 7}}), glm::dvec3(-2), glm::dvec3(10)},
      {"quarter-cylinder", quarter_cylinder(), glm::dvec3(-1), glm::dvec3(4)},
      {"quarter-annulus", quarter_annulus(), glm::dvec3(-0.5), glm::dvec3(2.5)},
      {"sphere-sector", sphere_sector(), glm::dvec3(-1), glm::dvec3(2.5)},
  };
  for (const Case& c : cases) {
    const auto segs = random_segments(rng, 1000, c.lo, c.hi);
    const auto t0 = std::chrono::steady_clock::now();
    const auto hits = reference_intersect(c.solid, segs);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    int n = 0;
    for (const auto& h : hits) n += h.hit;
    std::printf("[ reference ] %-16s %6zu segments, %4d hits: %.3f s, %.0f segments/s (%u threads)\n", c.name,
                segs.size(), n, s, segs.size() / s, std::thread::hardware_concurrency());
  }
}

}  // namespace
}  // namespace tpps
