// parse_json_text: the strict JSON reader every entry point uses (depth, duplicate keys,
// UTF-8, messages that do not echo input bytes).
#include <gtest/gtest.h>

#include <string>

#include "renderer/core/error.h"
#include "renderer/scene/json_text.h"
#include "renderer/scene/scene_json.h"

namespace tpps {
namespace {

UserError error_of(const std::string& text) {
  try {
    parse_json_text(text);
  } catch (const UserError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << text.substr(0, 80);
  return UserError("", "");
}

std::string nested(std::size_t depth, char open, char close) {
  return std::string(depth, open) + std::string(depth, close);
}

TEST(JsonText, ParsesOrdinaryValuesUnchanged) {
  const auto j = parse_json_text(R"({"a": [1, 2.5, -3, true, null, "x\u00e9"], "b": {"c": {}}})");
  EXPECT_EQ(j["a"][1], 2.5);
  EXPECT_EQ(j["a"][5], "x\xc3\xa9");
  EXPECT_TRUE(j["b"]["c"].is_object());
  EXPECT_EQ(parse_json_text("7"), 7);
}

TEST(JsonText, AcceptsTheDepthLimitAndRefusesOneMore) {
  EXPECT_NO_THROW(parse_json_text(nested(kMaxJsonDepth, '[', ']')));
  const UserError e = error_of(nested(kMaxJsonDepth + 1, '[', ']'));
  EXPECT_EQ(e.kind(), "invalid_json");
  EXPECT_NE(e.message().find("nested deeper than 256"), std::string::npos) << e.message();
}

TEST(JsonText, FiftyThousandNestedArraysOrObjectsAreRefusedWithThePath) {
  const UserError arrays = error_of(R"({"solids":[],"golden":)" + nested(50000, '[', ']') + "}");
  EXPECT_EQ(arrays.path().rfind("golden[0][0]", 0), 0u) << arrays.path();
  std::string objects;
  for (int i = 0; i < 50000; ++i) objects += "{\"k\":";
  objects += "1" + std::string(50000, '}');
  EXPECT_EQ(error_of(objects).kind(), "invalid_json");
}

TEST(JsonText, DuplicateKeysAreRefusedWithTheirPath) {
  const UserError e = error_of(R"({"solids": [{"preset": "prism", "preset": "tetrahedron"}]})");
  EXPECT_EQ(e.path(), "solids[0].preset");
  EXPECT_NE(e.message().find("duplicate key"), std::string::npos);
  EXPECT_NO_THROW(parse_json_text(R"([{"a": 1}, {"a": 2}])"));  // the same key in two objects is fine
}

TEST(JsonText, InvalidUtf8IsASyntaxErrorThatDoesNotEchoTheBytes) {
  for (const std::string bad : {"{\"method\": \"\xff\"}", "{\"\xc3\x28\": 1}", "[\"\xed\xa0\x80\"]"}) {
    const UserError e = error_of(bad);
    EXPECT_EQ(e.kind(), "invalid_json");
    EXPECT_NE(e.message().find("UTF-8"), std::string::npos) << e.message();
    EXPECT_EQ(e.message().find("last read"), std::string::npos) << e.message();
    EXPECT_EQ(nlohmann::json(e.message()).dump().find("\\u"), std::string::npos);  // plain ASCII: dump cannot throw
  }
}

TEST(JsonText, SyntaxErrorsNameTheByteButNotTheContent) {
  const UserError e = error_of("root:x:0:0:root:/root:/bin/bash\n");
  EXPECT_NE(e.message().find("at byte 1"), std::string::npos) << e.message();
  EXPECT_EQ(e.message().find("root"), std::string::npos) << e.message();
  EXPECT_EQ(error_of("[1e400]").kind(), "invalid_json");
}

TEST(GoldenMember, ItsShapeIsValidatedByTheSceneParser) {
  const std::string solids =
      R"("solids": [{"preset": "tetrahedron", "points": {"A": [0,0,0], "B": [1,0,0], "C": [0,1,0], "D": [0,0,1]}}])";
  EXPECT_NO_THROW(parse_scene(parse_json_text("{" + solids + R"(, "golden": {"fail": 0.1}})")));
  for (const auto& [golden, path] : std::vector<std::pair<std::string, std::string>>{
           {"[[[]]]", "golden"}, {R"({"fial": 1})", "golden.fial"}, {R"({"fail": "x"})", "golden.fail"},
           {R"({"failpercent": 101})", "golden.failpercent"}}) {
    try {
      parse_scene(parse_json_text("{" + solids + ", \"golden\": " + golden + "}"));
      ADD_FAILURE() << "accepted golden " << golden;
    } catch (const UserError& e) {
      EXPECT_EQ(e.path(), path) << golden;
    }
  }
}

}  // namespace
}  // namespace tpps
