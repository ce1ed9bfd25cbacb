// Property and regression tests of the GPU path against the oracle: thousands of random
// segments vs random solids of every preset, and the stability families. Tolerances are
// those of renderer/accuracy/compare.h; the failure counts recorded here are the ones in
// bench/results/stability-newton-fd.md (a regression guard: they may only go down).
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

#include "renderer/accuracy/stability_run.h"
#include "renderer/accuracy/trace.h"
#include "renderer/oracle/exact.h"
#include "renderer/oracle/polytope.h"
#include "test_solids.h"

namespace tpps {
namespace {

RenderDevice& device() {
  static RenderDevice d({});
  return d;
}

struct Outcome {
  Tally tally;
  long exact_self_mismatch = 0;
};

// Random solids of `preset`; segments from a sphere of 1.5 diameters around the centre
// through a random point of the cube of one diameter around it, extended to 4 times that
// (so both ends lie outside the solid).
Outcome random_segments(const std::string& preset, int solids, int per_solid, Method method) {
  std::mt19937_64 rng(11);
  Outcome out;
  for (int k = 0; k < solids; ++k) {
    glm::dvec3 a, b, c, d;
    do {
      a = testing::dyadic_point(rng), b = testing::dyadic_point(rng), c = testing::dyadic_point(rng),
      d = testing::dyadic_point(rng);
    } while (std::abs(glm::dot(b - a, glm::cross(c - a, d - a))) < 2.0);
    const Solid solid = testing::preset_solid(preset, a, b, c, d);
    const Polytope poly = solid_polytope(solid, "solid");
    glm::dvec3 centre(0.0);
    for (const glm::dvec3& v : poly.vertices) centre += v / double(poly.vertices.size());
    std::normal_distribution<double> n;
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    std::vector<Segment> segments;
    for (int i = 0; i < per_solid; ++i) {
      const glm::dvec3 p = centre + 1.5 * poly.diameter * glm::normalize(glm::dvec3(n(rng), n(rng), n(rng)));
      const glm::dvec3 x = centre + poly.diameter * glm::dvec3(u(rng), u(rng), u(rng));
      segments.push_back(float_rounded({p, p + 4.0 * (x - p)}));  // both ends outside
    }
    const auto exact = exact_intersect(solid, segments);
    const auto hits = trace_segments(device(), {solid}, segments, method, {});
    const auto again = trace_segments(device(), {solid}, segments, Method::Exact, {});  // via render_api
    for (std::size_t i = 0; i < hits.size(); ++i) {
      const Comparison cmp = compare_hit(hits[i], exact[i], segments[i], {poly}, {}, exact_reference({solid}));
      out.tally.add(cmp);
      if (cmp.verdict == Verdict::Wrong && std::getenv("TPPS_DEBUG_WRONG"))  // set it to see the cases
        std::printf("WRONG %s P=(%.17g,%.17g,%.17g) Q=(%.17g,%.17g,%.17g) gpu hit=%d [%.9g,%.9g] f%d/%d it=%d exact hit=%d [%.9g,%.9g] f%d/%d pts A=(%g,%g,%g) B=(%g,%g,%g) C=(%g,%g,%g) D=(%g,%g,%g)\n",
                    preset.c_str(), segments[i].p.x, segments[i].p.y, segments[i].p.z, segments[i].q.x, segments[i].q.y,
                    segments[i].q.z, hits[i].hit, hits[i].t_in, hits[i].t_out, hits[i].face_in, hits[i].face_out,
                    hits[i].iterations, exact[i].hit, exact[i].t_in, exact[i].t_out, exact[i].face_in, exact[i].face_out,
                    a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z, d.x, d.y, d.z);
      if (again[i].hit != exact[i].hit || again[i].t_in != exact[i].t_in || again[i].t_out != exact[i].t_out)
        ++out.exact_self_mismatch;
    }
  }
  return out;
}

TEST(GpuVsExact, RandomSegmentsOfEveryPresetAgreeExceptAmbiguous) {
  // preset, recorded wrong count for newton-fd (4 solids × 2048 segments each).
  const std::pair<const char*, long> recorded[] = {
      // The failures are real: Newton from σ⁽⁰⁾ = 0 starts at the collapsed corner of the
      // w=0/w=1 triangle (singular Jacobian) and misses that face on short chords.
      {"tetrahedron", 2}, {"prism", 2}, {"pyramid", 0}, {"parallelepiped", 0}};
  for (const auto& [preset, max_wrong] : recorded) {
    const Outcome o = random_segments(preset, 4, 2048, Method::NewtonFd);
    EXPECT_EQ(o.tally.segments, 8192);
    EXPECT_GT(o.tally.both_hit, 1500) << preset;
    EXPECT_LE(o.tally.wrong, max_wrong) << preset;
    EXPECT_EQ(o.tally.non_finite, 0) << preset;
    EXPECT_EQ(o.exact_self_mismatch, 0) << preset;
    std::printf("%s: %ld segments, %ld both hit, %ld wrong, %ld ambiguous, max |dt| %g\n", preset, o.tally.segments,
                o.tally.both_hit, o.tally.wrong, o.tally.ambiguous, o.tally.max_t_error);
  }
}

TEST(GpuVsExact, ExactThroughTheApiAgreesWithItself) {
  const Outcome o = random_segments("pyramid", 2, 512, Method::Exact);
  EXPECT_EQ(o.tally.agree, o.tally.segments);
  EXPECT_EQ(o.tally.max_t_error, 0.0);
}

TEST(StabilityRegression, NewtonFdFailureCountsStayAtOrBelowTheRecordedOnes) {
  // family -> recorded wrong, ambiguous (seed 1, 2048 segments over 8 solids per family),
  // under the strict yardstick (renderer/accuracy/compare.h: ambiguous only where the exact
  // answer changes under float32-sized perturbations) and newton-fd as the authors' program
  // runs it (the last iterate, open (0, 1), |det J| < Δ singular).
  const std::map<std::string, std::pair<long, long>> recorded = {
      {"generic", {0, 0}},         {"vertex", {163, 0}},       {"edge", {357, 0}},
      {"face-plane", {6, 1121}},   {"graze-1e-3", {3, 0}},     {"graze-1e-7", {0, 0}},
      {"sliver", {1, 0}},          {"offset-1e4", {176, 406}}, {"scaled-1e-4", {1035, 0}},
      {"eye-inside", {2048, 0}},   {"ends-on-face", {993, 0}}, {"degenerate-faces", {312, 0}}};
  const auto rows = run_stability(device(), stability_families(1), {Method::NewtonFd, Method::Exact});
  ASSERT_EQ(rows.size(), 2 * recorded.size());
  for (const StabilityRow& row : rows) {
    SCOPED_TRACE(row.family + " / " + to_string(row.method));
    EXPECT_EQ(row.tally.segments, 2048);
    EXPECT_EQ(row.tally.non_finite, 0);
    if (row.method == Method::Exact) {
      EXPECT_EQ(row.tally.agree, row.tally.segments);
      continue;
    }
    const auto& [wrong, ambiguous] = recorded.at(row.family);
    EXPECT_LE(row.tally.wrong, wrong);
    EXPECT_LE(row.tally.wrong + row.tally.ambiguous, wrong + ambiguous);
  }
}

}  // namespace
}  // namespace tpps
