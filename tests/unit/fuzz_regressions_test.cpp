// Regression tests for inputs the libFuzzer targets (fuzz/) found crashing or escaping with
// an exception other than tpps::UserError / expr::ParseError. Each input is inline, as the
// fuzzer wrote it; fuzz/RESULTS.md describes each finding and its fix.
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "renderer/core/error.h"
#include "renderer/expr/expr.h"
#include "renderer/scene/scene_json.h"

namespace tpps {
namespace {

// Runs the scene_fuzzer's path on `text`: every failure must be a UserError.
void expect_user_error_or_ok(std::string_view text) {
  try {
    nlohmann::json request = parse_json_text(text);
    try {
      (void)parse_scene(request);
    } catch (const UserError&) {
    }
    try {
      (void)parse_intersect_request(request);
    } catch (const UserError&) {
    }
  } catch (const UserError&) {
  }
}

// Finding 1 (scene_fuzzer, seed corpus edge-huge-number.json): a JSON number beyond double
// range made nlohmann::json throw out_of_range.406, which parse_json_text did not catch: the
// CLI answered "internal error" with exit 1 (the service a 500) instead of a 400.
TEST(FuzzRegressions, JsonNumberBeyondDoubleRangeIsAUserError) {
  const std::string_view input =
      R"({"solids": [{"preset": "tetrahedron", "points": {"A": [1e400,0,0], "B": [1,0,0], "C": [0,1,0], "D": [0,0,1]}}]})";
  try {
    parse_json_text(input);
    FAIL() << "1e400 accepted";
  } catch (const UserError& e) {
    EXPECT_EQ(e.kind(), "invalid_json");
    EXPECT_NE(std::string(e.what()).find("1e400"), std::string::npos) << e.what();
  }
  for (std::string_view text : {"1e400", "[-1e999]", R"({"segments": 1E+310})"})
    EXPECT_THROW(parse_json_text(text), UserError) << text;
  expect_user_error_or_ok(input);
}

}  // namespace
}  // namespace tpps
