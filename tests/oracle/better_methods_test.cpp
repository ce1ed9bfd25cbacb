// Issue 5's bar, under issue 15's strict yardstick: newton, planes and march make no wrong
// result on the stability suite (seeds 1 and 5), nothing is NaN, and generic rays agree with the oracle to 1e-5
// in t.
#include <fstream>
#include <map>
#include <tuple>

#include <gtest/gtest.h>

#include "tests/unit/test_device.h"

#include "renderer/accuracy/accuracy_report.h"
#include "renderer/accuracy/curved_accuracy.h"
#include "renderer/accuracy/stability_families.h"
#include "renderer/scene/scene_json.h"
#include "renderer/accuracy/stability_run.h"
#include "renderer/gl/render_device.h"

namespace tpps {
namespace {

using testing::device;

TEST(BetterMethods, StabilitySuiteAgainstTheOracle) {
  // Under the strict yardstick (renderer/accuracy/compare.h) newton, planes and march make no
  // wrong result on any family, seeds 1 and 5 (issue 15). What once failed: roots at the
  // tetrahedron's apex and on its collapsed edge (singular face Jacobian; crossing directions
  // whose sign flips across the collapse; an inside test that stalled or overshot there),
  // segments lying in a face plane (a stalled Newton step taken for a root; boundary points
  // called outside near the apex; a vertex touched in the plane at a segment's end), clusters
  // of band-accepted crossings at a vertex grazed 1e-7 off. Seed 5 also holds a grazing ray on
  // which march once took a band-accepted root beyond a face's edge; seed 1 a sliver chord whose
  // two roots march once merged as one. The map stays for counts that may only go down.
  const std::map<std::tuple<std::uint64_t, std::string, Method>, long> known = {};
  for (std::uint64_t seed : {1u, 5u}) {
    const auto rows = run_stability(device(), stability_families(seed), {Method::Newton, Method::Planes, Method::March});
    ASSERT_EQ(rows.size(), 36u);
    for (const StabilityRow& row : rows) {
      SCOPED_TRACE("seed " + std::to_string(seed) + ": " + row.family + " / " + to_string(row.method));
      EXPECT_EQ(row.tally.segments, 2048);
      EXPECT_EQ(row.tally.non_finite, 0);
      const auto it = known.find({seed, row.family, row.method});
      EXPECT_LE(row.tally.wrong, it == known.end() ? 0 : it->second);
      if (row.family == "generic" || row.family == "offset-1e4" || row.family == "scaled-1e-4" || row.family == "sliver") {
        EXPECT_LE(row.tally.max_t_error, 1e-5);
      }
    }
  }
}

TEST(BetterMethods, CurvedSolidsAgreeWithTheCpuReference) {
  // A quarter cylinder and a non-convex quarter annulus, every pixel ray against the CPU
  // reference (double): newton and march make no mismatch; the paper's newton-fd picks wrong
  // roots on the curved face (recorded as a finding, not asserted).
  for (const char* file : {"cylinder-sector", "annulus-sector"}) {
    std::ifstream in(std::string(TPPS_SOURCE_DIR) + "/examples/" + file + ".json");
    nlohmann::json scene = nlohmann::json::parse(in);
    scene["image"]["width"] = 96;
    scene["image"]["height"] = 72;
    const Scene s = parse_scene(scene);
    for (Method m : {Method::Newton, Method::March}) {
      SCOPED_TRACE(std::string(file) + " / " + to_string(m));
      const CurvedAccuracy r = run_curved_accuracy(device(), s, m);
      EXPECT_GT(r.hits_reference, 500);
      EXPECT_EQ(r.holes, 0);
      EXPECT_EQ(r.spurious, 0);
      EXPECT_EQ(r.depth_off, 0);
      EXPECT_LE(r.t_error.max, 1e-5);
    }
  }
}

TEST(BetterMethods, DoublePrecisionPlanesIsCloserToTheOracle) {
  // Every pixel ray of the tetrahedron example: fp64 clipping leaves only the rounding of
  // t to float (max |Δt| ~1e-7), below the float32 clip's error.
  std::ifstream in(std::string(TPPS_SOURCE_DIR) + "/examples/tetrahedron.json");
  nlohmann::json scene = nlohmann::json::parse(in);
  scene["image"] = {{"width", 96}, {"height", 72}};
  scene["method"] = "planes";
  AccuracyOptions options;
  options.method = Method::Planes;
  const AccuracyReport single = run_accuracy(device(), parse_scene(scene), options);
  scene["method_options"] = {{"precision", "double"}};
  const AccuracyReport dual = run_accuracy(device(), parse_scene(scene), options);
  EXPECT_GT(dual.hits_reference, 400);
  EXPECT_EQ(dual.tally.wrong, 0);
  EXPECT_LE(dual.t_error.max, 2e-7);
  EXPECT_LT(dual.t_error.max, single.t_error.max);
}

TEST(BetterMethods, TessellationBaselineConvergesAsOneOverNSquared) {
  // The baseline of the speed-versus-accuracy chart: flat faces are exact at N = 1 (against
  // the exact oracle); on a curved face the chord error falls as 1/N², so 4x the quads per
  // side must cut the largest depth error by well over 8x (16x in the limit).
  {
    std::ifstream in(std::string(TPPS_SOURCE_DIR) + "/examples/tetrahedron.json");
    nlohmann::json scene = nlohmann::json::parse(in);
    scene["image"] = {{"width", 96}, {"height", 72}};
    scene["method"] = "tessellate";
    scene["method_options"] = {{"tessellation", 1}};
    AccuracyOptions options;
    options.method = Method::Tessellate;
    const AccuracyReport r = run_accuracy(device(), parse_scene(scene), options);
    EXPECT_GT(r.hits_reference, 400);
    EXPECT_EQ(r.tally.wrong, 0);
    EXPECT_LE(r.t_error.max, 1e-5);
  }
  std::ifstream in(std::string(TPPS_SOURCE_DIR) + "/examples/cylinder-sector.json");
  nlohmann::json scene = nlohmann::json::parse(in);
  scene["image"] = {{"width", 96}, {"height", 72}};
  scene["method"] = "tessellate";
  double previous = 0.0;
  for (int n : {4, 16, 64}) {
    SCOPED_TRACE("N = " + std::to_string(n));
    scene["method_options"] = {{"tessellation", n}};
    const CurvedAccuracy r = run_curved_accuracy(device(), parse_scene(scene), Method::Tessellate);
    EXPECT_GT(r.hits_reference, 400);
    EXPECT_LE(r.holes + r.spurious, r.hits_reference / 50);  // silhouette pixels of the chords
    EXPECT_GT(r.t_error.max, 1e-7);                          // a chord is not the arc
    if (previous > 0.0) {
      EXPECT_LT(r.t_error.max, previous / 8.0);
    }
    previous = r.t_error.max;
  }
}

}  // namespace
}  // namespace tpps
