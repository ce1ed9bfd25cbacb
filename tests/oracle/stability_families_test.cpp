// The stability families are reproducible and mean what their names say, judged by the
// oracle: rays through vertices and edges hit, grazing rays outside miss, eyes inside start
// inside, segments ending on a face end on it.
#include <gtest/gtest.h>

#include "renderer/accuracy/stability_families.h"
#include "renderer/oracle/exact.h"

namespace tpps {
namespace {

const StabilityFamily& family(const std::vector<StabilityFamily>& all, const std::string& name) {
  for (const StabilityFamily& f : all)
    if (f.name == name) return f;
  throw std::runtime_error("no family " + name);
}

TEST(StabilityFamilies, SameSeedSameSegments) {
  const auto a = stability_families(5, 64, 4), b = stability_families(5, 64, 4);
  ASSERT_EQ(a.size(), 12u);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t k = 0; k < a[i].cases.size(); ++k)
      for (std::size_t s = 0; s < a[i].cases[k].segments.size(); ++s) {
        EXPECT_EQ(a[i].cases[k].segments[s].p, b[i].cases[k].segments[s].p);
        EXPECT_EQ(a[i].cases[k].segments[s].q, b[i].cases[k].segments[s].q);
      }
  EXPECT_NE(stability_families(6, 64, 4)[0].cases[0].segments[0].p, a[0].cases[0].segments[0].p);
}

TEST(StabilityFamilies, ExactAnswersMatchTheConstruction) {
  const auto all = stability_families(1, 256, 8);
  for (const char* name : {"vertex", "edge", "degenerate-faces", "ends-on-face"})
    for (const StabilityCase& c : family(all, name).cases)
      for (const SegmentHit& h : exact_intersect(c.solid, c.segments)) EXPECT_TRUE(h.hit) << name;
  for (const StabilityCase& c : family(all, "ends-on-face").cases)
    for (const SegmentHit& h : exact_intersect(c.solid, c.segments)) {
      EXPECT_EQ(h.t_out, 1.0);
      EXPECT_GE(h.face_out, 0);
    }
  for (const StabilityCase& c : family(all, "eye-inside").cases)
    for (const SegmentHit& h : exact_intersect(c.solid, c.segments)) {
      ASSERT_TRUE(h.hit);
      EXPECT_EQ(h.t_in, 0.0);
      EXPECT_EQ(h.face_in, -1);
      EXPECT_GT(h.t_out, 0.0);
    }
  for (const char* name : {"graze-1e-3", "graze-1e-7"})
    for (const StabilityCase& c : family(all, name).cases) {
      const auto hits = exact_intersect(c.solid, c.segments);
      for (std::size_t i = 0; i < hits.size(); i += 2) EXPECT_FALSE(hits[i].hit) << name;  // outside
      for (std::size_t i = 1; i < hits.size(); i += 2) EXPECT_TRUE(hits[i].hit) << name;   // inside
    }
}

}  // namespace
}  // namespace tpps
