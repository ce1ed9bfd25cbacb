// Crossings the methods used to miss, each a scene the peer bench found (issue 15; cases and
// what went wrong in tests/peer/missed_crossings.json): a fold of the outer sphere whose exit
// no raster-newton fragment reached, a grown border whose seed converged to the crossing
// beyond the border, march deciding "ends inside" from a point between, newton finding no
// crossing on a segment that starts inside, newton's entry found twice at an edge while the
// exit was missed, a chord of the sphere sector between newton's five seeds, a segment wholly
// inside the sphere sector whose first inside test (from the centre) failed near the pole, a
// short second interval of the annular sector whose re-entry Newton missed (two exits in a row,
// march), and newton's reversed chord ulps outside a tetrahedron's vertex. Each must now agree
// with the Embree peer on every ray (pixel rays of the scene's camera and the listed segments).
// Before the fixes each case failed here: 1, 3, 1 (march, and auto which runs it), 1, 1, 1
// (newton), 1 + 1 (march, auto), 1 (march) and 1 (newton) wrong rays.
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "renderer/peer/peer_run.h"
#include "renderer/scene/methods.h"
#include "renderer/scene/scene_json.h"

namespace tpps::peer {
namespace {

RenderDevice& device() {
  static RenderDevice d({});
  return d;
}

nlohmann::json cases() {
  std::ifstream in(std::string(TPPS_SOURCE_DIR) + "/tests/peer/missed_crossings.json");
  return nlohmann::json::parse(in);
}

glm::dvec3 f32(const nlohmann::json& p) {
  return {static_cast<float>(p[0].get<double>()), static_cast<float>(p[1].get<double>()),
          static_cast<float>(p[2].get<double>())};
}

TEST(MissedCrossings, EveryCaseAgreesWithThePeer) {
  const nlohmann::json all = cases();
  ASSERT_EQ(all.size(), 9u);
  for (const nlohmann::json& c : all) {
    SCOPED_TRACE(c["name"].get<std::string>() + ": " + c["why"].get<std::string>());
    PeerScene ps;
    ps.family = c["family"].get<std::string>();
    ps.description = c["scene"].dump();
    ps.scene = parse_scene(c["scene"]);
    for (const nlohmann::json& s : c["segments"]) ps.segments.push_back({f32(s[0]), f32(s[1])});
    std::vector<Method> methods;
    for (const nlohmann::json& m : c["methods"]) methods.push_back(parse_method(m.get<std::string>(), "method"));
    const SceneResult r = run_peer_scene(device(), ps, methods, 8);
    for (const WrongCase& w : r.wrong) std::printf("%s\n", describe(w).c_str());
    for (Method m : methods) {
      SCOPED_TRACE(to_string(m));
      const MethodTally& t = r.methods.at(m);
      EXPECT_GT(t.rays, 0);
      EXPECT_EQ(t.refused_scenes, 0);
      EXPECT_EQ(t.wrong, 0);
    }
  }
}

}  // namespace
}  // namespace tpps::peer
