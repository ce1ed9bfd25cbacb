// Schema validation: valid requests parse to the right values; invalid ones fail with the
// exact JSON path and problem.
#include <gtest/gtest.h>

#include "renderer/core/error.h"
#include "renderer/scene/scene_json.h"

namespace tpps {
namespace {

using nlohmann::json;

json tetra() {
  return json::parse(R"({"solids": [{"preset": "tetrahedron",
      "points": {"A": [0,0,0], "B": [3,5,0], "C": [8,3,0], "D": [4,2,7]}}]})");
}

// Expects parse_scene to fail at `path` with a message containing `fragment`.
void expect_error(const json& request, const std::string& path, const std::string& fragment) {
  try {
    parse_scene(request);
    FAIL() << "accepted: " << request.dump();
  } catch (const UserError& e) {
    EXPECT_EQ(e.path(), path) << e.what();
    EXPECT_NE(e.message().find(fragment), std::string::npos) << e.what();
  }
}

TEST(SceneJson, ParsesPresetWithDefaults) {
  Scene s = parse_scene(tetra());
  ASSERT_EQ(s.solids.size(), 1u);
  EXPECT_EQ(s.solids[0].preset, "tetrahedron");
  EXPECT_EQ(s.solids[0].point_names, (std::vector<std::string>{"A", "B", "C", "D"}));
  EXPECT_EQ(s.image.width, 640);
  EXPECT_EQ(s.image.height, 480);
  EXPECT_EQ(s.method, Method::Auto);
  EXPECT_DOUBLE_EQ(s.method_options.delta, 1e-3);
  EXPECT_EQ(s.method_options.max_iterations, 100);
  EXPECT_NEAR(s.camera.fov_y_deg, 2 * std::atan(0.5) * 180 / M_PI, 1e-12);
}

TEST(SceneJson, WeightsSolidFillsOmittedWeight) {
  json r = json::parse(R"({"solids": [{"points": {"A": [0,0,0], "B": [1,0,0], "C": [0,1,0], "D": [0,0,1]},
      "weights": {"B": "u", "C": "v", "D": "w"}}]})");
  Scene s = parse_scene(r);
  const Solid& solid = s.solids[0];
  ASSERT_EQ(solid.weights.size(), 4u);
  EXPECT_DOUBLE_EQ(expr::eval(*solid.weights[0], 0.2, 0.3, 0.1), 0.4);  // A = 1 - u - v - w
}

TEST(SceneJson, RejectsWithPathAndReason) {
  json r = tetra();
  r["solids"][0]["points"]["B"] = json::array({1, 2});
  expect_error(r, "solids[0].points.B", "expected 3 finite numbers");
  r = tetra();
  r["solids"][0]["points"]["B"] = json::array({1, "x", 2});
  expect_error(r, "solids[0].points.B[1]", "expected a number");
  r = tetra();
  r["solids"][0]["colour"] = json::array({1, 0, 0});
  expect_error(r, "solids[0].colour", "did you mean 'color'");
  r = tetra();
  r["imge"] = json::object();
  expect_error(r, "imge", "did you mean 'image'");
  r = tetra();
  r["solids"][0]["preset"] = "tetrahedra";
  expect_error(r, "solids[0].preset", "did you mean 'tetrahedron'");
  r = tetra();
  r["image"] = {{"width", 9000}};
  expect_error(r, "image.width", "out of range");
  r = tetra();
  r["image"] = {{"width", 8192}, {"height", 4096}};
  expect_error(r, "image.width", "exceeds the limit");
  r = tetra();
  r["image"] = {{"format", "jpg"}};
  expect_error(r, "image.format", "\"png\" or \"exr\"");
  r = tetra();
  r["method"] = "newton-df";
  expect_error(r, "method", "did you mean 'newton-fd'");
  r = tetra();
  r["solids"][0]["points"].erase("D");
  expect_error(r, "solids[0].points.D", "missing");
  r = tetra();
  r["solids"][0]["points"]["D"] = json::array({1, 1, 0});  // coplanar with A, B, C
  expect_error(r, "solids[0].points", "do not span 3D");
  r = tetra();
  r["solids"] = json::array();
  expect_error(r, "solids", "1 to 64");
  expect_error(json::parse("{}"), "solids", "required");
  r = tetra();
  r["camera"] = {{"orbit", {{"theta", 1}}}, {"eye", {1, 2, 3}}};
  expect_error(r, "camera.eye", "not both");
  r = tetra();
  r["method_options"] = {{"max_iterations", 0}};
  expect_error(r, "method_options.max_iterations", "out of range");
}

TEST(SceneJson, WeightErrorsCarryColumnAndSum) {
  json r = json::parse(R"({"solids": [{"points": {"A": [0,0,0], "B": [1,0,0], "C": [0,1,0], "D": [0,0,1]},
      "weights": {"B": "u", "C": "v*", "D": "w"}}]})");
  expect_error(r, "solids[0].weights.C", "column 3");
  r["solids"][0]["weights"] = {{"A", "1-u-v-w"}, {"B", "u"}, {"C", "v"}, {"D", "2*w"}};
  expect_error(r, "solids[0].weights", "sum to");
  r["solids"][0]["weights"] = {{"B", "u"}, {"C", "v"}};
  expect_error(r, "solids[0].weights.D", "only one weight may be omitted");
  r["solids"][0]["weights"] = {{"B", "u"}, {"C", "v"}, {"E", "w"}};
  expect_error(r, "solids[0].weights.E", "no point named 'E'");
}

TEST(SceneJson, InvalidJsonNamesTheByte) {
  try {
    parse_json_text("{\"solids\": [");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_EQ(e.kind(), "invalid_json");
    EXPECT_NE(e.message().find("byte"), std::string::npos);
  }
}

TEST(SceneJson, IntersectRequest) {
  json r = json::parse(R"({"solid": {"preset": "tetrahedron",
      "points": {"A": [0,0,0], "B": [3,5,0], "C": [8,3,0], "D": [4,2,7]}},
      "segments": [[[7,5,4],[0,1,2]]]})");
  IntersectRequest req = parse_intersect_request(r);
  ASSERT_EQ(req.segments.size(), 1u);
  EXPECT_EQ(req.segments[0].p, glm::dvec3(7, 5, 4));
  r["segments"][0][1] = json::array({7, 5, 4});
  try {
    parse_intersect_request(r);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_EQ(e.path(), "segments[0]");
  }
}

}  // namespace
}  // namespace tpps

namespace tpps {
namespace {

TEST(SceneJson, ExpressionBudgetPerRequest) {
  // Each weight is under the 4 KiB limit, all of them together are not: refused before any
  // expression is parsed or evaluated.
  std::string long_weight = "u";
  while (long_weight.size() < 4000) long_weight += "+u*0";
  nlohmann::json solid = {{"points", {{"A", {0, 0, 0}}, {"B", {1, 0, 0}}, {"C", {0, 1, 0}}, {"D", {0, 0, 1}}}},
                          {"weights", {{"B", long_weight}, {"C", long_weight}, {"D", long_weight}}}};
  nlohmann::json request = {{"solids", {solid, solid}}};
  try {
    parse_scene(request);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_EQ(e.path(), "solids");
    EXPECT_NE(e.message().find("limit 16384"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tpps
