// The accuracy report on the example scene: exact against itself is perfect; newton-fd
// stays at the recorded counts.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "renderer/accuracy/accuracy_report.h"
#include "renderer/scene/scene_json.h"

namespace tpps {
namespace {

Scene example_scene(int width, int height) {
  std::ifstream in(std::string(TPPS_SOURCE_DIR) + "/examples/tetrahedron.json");
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j = parse_json_text(text.str());
  j["image"]["width"] = width;
  j["image"]["height"] = height;
  return parse_scene(j);
}

RenderDevice& device() {
  static RenderDevice d({});
  return d;
}

TEST(AccuracyReport, ExactAgainstItselfHasNoMismatch) {
  AccuracyOptions o;
  o.method = Method::Exact;
  o.heatmap = true;
  const AccuracyReport r = run_accuracy(device(), example_scene(160, 120), o);
  EXPECT_EQ(r.tally.segments, 160 * 120);
  EXPECT_EQ(r.tally.wrong, 0);
  EXPECT_EQ(r.tally.ambiguous, 0);
  EXPECT_EQ(r.t_error.max, 0.0);
  EXPECT_GT(r.hits_reference, 1000);
  EXPECT_EQ(r.hits_method, r.hits_reference);
  EXPECT_LT(r.normal_deg.max, 1e-6);
  EXPECT_EQ(r.heatmap.color.size(), 160u * 120u * 4u);
  const nlohmann::json j = accuracy_json(r);
  EXPECT_EQ(j["coverage"]["wrong"], 0);
  EXPECT_EQ(j["against"], "exact");
}

TEST(AccuracyReport, NewtonFdStaysAtTheRecordedCounts) {
  AccuracyOptions o;
  o.method = Method::NewtonFd;
  const AccuracyReport r = run_accuracy(device(), example_scene(320, 240), o);
  // Recorded (llvmpipe, 320×240): 0 wrong, 0 ambiguous; max |Δt| about 2e-7.
  EXPECT_LE(r.tally.wrong, 0);
  EXPECT_LE(r.tally.ambiguous, 0);
  EXPECT_EQ(r.hits_method, r.hits_reference);
  EXPECT_LT(r.t_error.max, 1e-6);
  // The authors' normal (origin shifted, direction kept) is the facet normal up to the
  // difference step: 0.04° on average (keeping Q fixed gave 22°).
  EXPECT_LT(r.normal_deg.sum / r.normal_deg.count, 0.5);
  long total = 0;
  for (const auto& [steps, count] : r.iterations) total += count;
  EXPECT_EQ(total, 320 * 240);
}

}  // namespace
}  // namespace tpps
