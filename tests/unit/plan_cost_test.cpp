// Planning cost and stopping: the expression cost limit (hostile requests refused with the
// field named, every shipped scene accepted), sampling unchanged by the evaluation tape, and
// planning that stops with gl::DrawCancelled on a passed deadline or a cancelled job.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "renderer/core/error.h"
#include "renderer/geometry/face_planes.h"
#include "renderer/gl/glsl_validate.h"
#include "renderer/scene/methods.h"
#include "renderer/scene/presets.h"
#include "renderer/plan/render_plan.h"
#include "renderer/resolve/resolved_scene.h"
#include "renderer/scene/scene_json.h"
#include "renderer/plan/shader_codegen.h"
#include "renderer/geometry/solid_checks.h"

namespace tpps {
namespace {

using nlohmann::json;

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

// n terms `before` i `after`, i = 0..n-1: distinct, so none is shared.
std::string terms(const std::string& before, const std::string& after, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += before + std::to_string(i) + after;
  return out;
}

// Five points; weights for X, Y, Z, W given (C omitted: 1 minus the others).
json five_point_scene(const std::vector<std::string>& weights, double shift = 0.0) {
  json points = {{"C", {shift, 0, 0}}, {"X", {2 + shift, 0, 0}}, {"Y", {shift, 2, 0}}, {"Z", {shift, 0, 3}},
                 {"W", {1 + shift, 1, 1}}};
  json w;
  const char* names[] = {"X", "Y", "Z", "W"};
  for (std::size_t i = 0; i < weights.size(); ++i) w[names[i]] = weights[i];
  return {{"solids", {{{"points", points}, {"weights", w}}}}, {"image", {{"width", 64}, {"height", 48}}}};
}

// The request of issue #17: four 4 KB weights u+0*u+0*u+... (within the byte limits).
json reported_request() {
  auto fill = [](std::string head, const std::string& term) {
    while (head.size() + term.size() <= expr::kMaxExpressionBytes) head += term;
    return head;
  };
  return five_point_scene({fill("u", "+0*u"), fill("v", "+0*v"), fill("w", "+0*w"), fill("0", "+0*u")});
}

// A solid no earlier test sampled (the sampling results are memoised by content).
Scene fresh_scene(const std::string& method) {
  static int count = 0;
  json j = five_point_scene({"u*(1-v)", "v*(1+u*w)", "w", "0"}, 0.001 * ++count);
  j["method"] = method;
  return parse_scene(j);
}

gl::StopToken passed_deadline() {
  return {nullptr, std::chrono::steady_clock::now() - std::chrono::milliseconds(1)};
}

template <class F>
void expect_stops(F&& work, bool deadline, const std::string& what) {
  try {
    work();
    FAIL() << what << " did not stop";
  } catch (const gl::DrawCancelled& e) {
    EXPECT_EQ(e.deadline(), deadline) << what;
  }
}

TEST(PlanCost, ReportedRequestIsRefusedNamingTheWeight) {
  try {
    parse_scene(reported_request());
    FAIL() << "the request of issue #17 was accepted";
  } catch (const UserError& e) {
    EXPECT_EQ(e.path().rfind("solids[0].weights.", 0), 0u) << e.what();
    EXPECT_NE(e.path(), "solids[0].weights.C") << "C is the omitted weight, which the request did not write";
    EXPECT_NE(e.message().find("expression too costly ("), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("limit " + std::to_string(kMaxSolidCost) + " per solid"), std::string::npos) << e.what();
  }
}

TEST(PlanCost, OneWeightOverTheLimitIsNamedWithItsOwnCost) {
  const std::string costly = "u" + terms("+sin(u*v+", ")*0", 250);  // ~3,700 units
  try {
    parse_scene(five_point_scene({"u", costly, "w", "0"}));
    FAIL() << "accepted";
  } catch (const UserError& e) {
    EXPECT_EQ(e.path(), "solids[0].weights.Y") << e.what();
    EXPECT_NE(e.message().find("expression too costly"), std::string::npos) << e.what();
  }
}

TEST(PlanCost, TheRequestAsAWholeHasALimit) {
  // Each solid within its limit, three together over the request's.
  const std::string heavy = "u" + terms("+0*sin(u+v*w+", ")", 100);  // ~1,600 units
  json j = five_point_scene({heavy, "v", "w", "0"});
  j["solids"].push_back(j["solids"][0]);
  j["solids"].push_back(j["solids"][0]);
  ASSERT_NO_THROW(parse_solid(j["solids"][0], "solids[0]", 0));
  try {
    parse_scene(j);
    FAIL() << "accepted";
  } catch (const UserError& e) {
    EXPECT_EQ(e.path(), "solids[2].weights.X") << e.what();
    EXPECT_NE(e.message().find("per request"), std::string::npos) << e.what();
  }
}

TEST(PlanCost, EveryShippedSceneAndPresetIsWithinTheLimits) {
  int scenes = 0;
  for (const char* dir : {"/examples", "/tests/golden"})
    for (const auto& entry : std::filesystem::directory_iterator(std::string(TPPS_SOURCE_DIR) + dir)) {
      if (entry.path().extension() != ".json") continue;
      std::ifstream in(entry.path());
      std::stringstream text;
      text << in.rdbuf();
      json j = parse_json_text(text.str());
      j.erase("golden");
      std::vector<Solid> solids;
      if (j.contains("segments"))
        ASSERT_NO_THROW(solids = {parse_intersect_request(j).solid}) << entry.path();
      else
        ASSERT_NO_THROW(solids = parse_scene(j).solids) << entry.path();
      for (const Solid& s : solids) EXPECT_LE(weights_cost(s), 75) << entry.path();  // solid_checks.h says so
      ++scenes;
    }
  EXPECT_GE(scenes, 15);
  for (const Preset& p : presets()) {
    Solid s;
    for (const std::string& w : p.weights) s.weights.push_back(expr::parse(w));
    EXPECT_LE(weights_cost(s), 27) << p.name;
  }
}

TEST(PlanCost, CostlyButAllowedRequestPlansAValidProgram) {
  // A 500-factor product: newton's derivative of it is quadratic as a tree; the generated
  // program shares it through locals, grows linearly with the product, and glslang takes it.
  auto generated = [](int factors) {
    json j = five_point_scene({"u" + repeat("*u", factors - 1), "v", "w", "0"});
    j["method"] = "newton";
    const Scene scene = parse_scene(j);
    const RenderPlan plan = plan_render(resolve_scene(scene), kOutColor);
    EXPECT_NO_THROW(gl::validate_glsl(plan.fragment_source, true)) << factors;
    ShaderFeatures f;
    f.derivatives = true;
    return generate_solids_glsl(scene.solids, f).size();
  };
  const std::size_t half = generated(250), full = generated(500);
  EXPECT_LT(full, 3 * half) << "generated GLSL grows faster than linearly: " << half << " -> " << full << " bytes";
}

// Sampling through the tape gives the values of the per-point evaluation it replaced.
TEST(PlanCost, SampledBoundsAreThoseOfEvaluatePoint) {
  for (const char* name : {"twisted-prism", "sphere-sector", "annulus-sector"}) {
    std::ifstream in(std::string(TPPS_SOURCE_DIR) + "/examples/" + name + ".json");
    std::stringstream text;
    text << in.rdbuf();
    const Solid solid = parse_scene(parse_json_text(text.str())).solids[0];
    Bounds expected{glm::dvec3(INFINITY), glm::dvec3(-INFINITY)};
    for (int a = 0; a <= 16; ++a)
      for (int b = 0; b <= 16; ++b)
        for (int c = 0; c <= 16; ++c) {
          const glm::dvec3 m = evaluate_point(solid, a / 16.0, b / 16.0, c / 16.0);
          expected.lo = glm::min(expected.lo, m);
          expected.hi = glm::max(expected.hi, m);
        }
    constexpr double g = 0.3819660112501051;  // the staggered grid between (solid_checks.cpp)
    for (int a = 0; a < 16; ++a)
      for (int b = 0; b < 16; ++b)
        for (int c = 0; c < 16; ++c) {
          const glm::dvec3 m = evaluate_point(solid, (a + g) / 16.0, (b + g) / 16.0, (c + g) / 16.0);
          expected.lo = glm::min(expected.lo, m);
          expected.hi = glm::max(expected.hi, m);
        }
    const glm::dvec3 extent = expected.hi - expected.lo;
    const glm::dvec3 margin = 0.05 * extent + 1e-9 * std::max({extent.x, extent.y, extent.z});
    const Bounds got = sampled_bounds(solid);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(got.lo[k], expected.lo[k] - margin[k]) << name;
      EXPECT_EQ(got.hi[k], expected.hi[k] + margin[k]) << name;
    }
    const std::vector<Bounds> faces = all_face_bounds(solid, got);
    ASSERT_EQ(faces.size(), 6u);
    for (int face = 0; face < 6; ++face) {
      Bounds f{glm::dvec3(INFINITY), glm::dvec3(-INFINITY)};
      for (int i = 0; i <= 32; ++i)
        for (int j = 0; j <= 32; ++j) {
          const double x = i / 32.0, y = j / 32.0, c = face & 1;
          const glm::dvec3 m = face < 2 ? evaluate_point(solid, c, x, y)
                                        : face < 4 ? evaluate_point(solid, x, c, y) : evaluate_point(solid, x, y, c);
          f.lo = glm::min(f.lo, m);
          f.hi = glm::max(f.hi, m);
        }
      const glm::dvec3 fm = 0.1 * (f.hi - f.lo) + 1e-6 * glm::length(got.hi - got.lo);
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(faces[face].lo[k], f.lo[k] - fm[k]) << name << " face " << face;
        EXPECT_EQ(faces[face].hi[k], f.hi[k] + fm[k]) << name << " face " << face;
      }
    }
  }
}

TEST(PlanStop, PassedDeadlineStopsPlanning) {
  for (const char* method : {"auto", "newton", "planes", "newton-fd", "march", "tessellate"}) {
    const Scene scene = fresh_scene(method);
    expect_stops([&] { plan_render(resolve_scene(scene, passed_deadline()), kOutColor, passed_deadline()); }, true, std::string("plan_render ") + method);
  }
  IntersectRequest r;
  r.solid = fresh_scene("auto").solids[0];
  r.segments.push_back({{-1, -1, -1}, {3, 3, 3}});
  expect_stops([&] { plan_intersect(resolve_intersect(r, passed_deadline()), passed_deadline()); }, true, "plan_intersect");
}

TEST(PlanStop, CancelledJobStopsPlanning) {
  std::atomic<bool> cancel{true};
  const gl::StopToken stop{&cancel, std::nullopt};
  const Scene scene = fresh_scene("newton");
  expect_stops([&] { plan_render(resolve_scene(scene, stop), kOutColor, stop); }, false, "plan_render");
  cancel = false;
  EXPECT_NO_THROW(plan_render(resolve_scene(scene), kOutColor, stop));
}

// The loops themselves poll (not only plan_render's entry): each sampling step and the code
// generation stop on their own.
TEST(PlanStop, SamplingAndCodeGenerationPoll) {
  std::atomic<bool> cancel{true};
  const gl::StopToken cancelled{&cancel, std::nullopt};
  const Solid solid = fresh_scene("auto").solids[0];
  expect_stops([&] { sampled_bounds(solid, passed_deadline()); }, true, "sampled_bounds");
  expect_stops([&] { all_face_bounds(solid, sampled_bounds(solid), cancelled); }, false, "all_face_bounds");
  expect_stops([&] { analyze_faces(solid, sampled_bounds(solid), passed_deadline()); }, true, "analyze_faces");
  expect_stops([&] { check_weights_sum_to_one(solid, "solids[0]", cancelled); }, false, "check_weights_sum_to_one");
  Scene one;
  one.solids = {solid};
  expect_stops([&] { resolve_scene(one, cancelled); }, false, "resolve_scene");
  ShaderFeatures f;
  f.derivatives = true;
  expect_stops([&] { generate_solids_glsl({solid}, f, passed_deadline()); }, true, "generate_solids_glsl");
  // Not stopped: the same calls succeed.
  cancel = false;
  EXPECT_NO_THROW(analyze_faces(solid, sampled_bounds(solid), cancelled));
  EXPECT_NO_THROW(generate_solids_glsl({solid}, f, cancelled));
}

}  // namespace
}  // namespace tpps
