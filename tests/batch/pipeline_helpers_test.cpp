// Unit tests of the pure helpers behind the CLI in pipelines: --set, TPPS_* names, JUnit XML,
// NO_COLOR.
#include <cstdlib>

#include <gtest/gtest.h>

#include "cli/env_flags.h"
#include "cli/junit_report.h"
#include "cli/scene_set.h"
#include "cli/term_style.h"
#include "renderer/core/error.h"

using namespace tpps::cli;

TEST(SceneSet, ParsesJsonElseString) {
  auto sets = parse_sets({"/image/width=320", "/method=planes", "/solids/0/points/D=[4,2,8]", "/a/b=x=y"});
  ASSERT_EQ(sets.size(), 4u);
  EXPECT_EQ(sets[0].value, 320);
  EXPECT_EQ(sets[1].value, "planes");
  EXPECT_EQ(sets[2].value, nlohmann::json::parse("[4,2,8]"));
  EXPECT_EQ(sets[3].value, "x=y");  // the first '=' splits
  nlohmann::json scene = {{"solids", nlohmann::json::array({nlohmann::json::object()})}};
  apply_sets(scene, sets);
  EXPECT_EQ(scene["image"]["width"], 320);  // missing objects are created
  EXPECT_EQ(scene["solids"][0]["points"]["D"], nlohmann::json::parse("[4,2,8]"));
  EXPECT_EQ(scene["a"]["b"], "x=y");
}

TEST(SceneSet, RefusesBadPointersNamingThem) {
  for (const char* bad : {"image/width=1", "/image/width", "/a~2=1"}) {
    try {
      parse_sets({bad});
      ADD_FAILURE() << bad;
    } catch (const tpps::UserError& e) {
      EXPECT_EQ(e.path(), "--set") << bad;
    }
  }
  nlohmann::json scene = {{"image", {{"width", 3}}}, {"solids", nlohmann::json::array({1})}};
  for (const char* bad : {"/image/width/x=1", "/solids/5=1", "/solids/x=1"}) {
    try {
      apply_sets(scene, std::vector<std::string>{bad});
      ADD_FAILURE() << bad;
    } catch (const tpps::UserError& e) {
      const std::string pointer = std::string(bad).substr(0, std::string(bad).find('='));
      EXPECT_NE(e.message().find(pointer), std::string::npos) << e.what();
    }
  }
  apply_sets(scene, std::vector<std::string>{"/solids/1=2", "/solids/-=3"});  // the end, and append
  EXPECT_EQ(scene["solids"], nlohmann::json::parse("[1,2,3]"));
}

TEST(EnvFlags, OneRule) {
  EXPECT_EQ(env_name_for_flag("port"), "TPPS_PORT");
  EXPECT_EQ(env_name_for_flag("max-client-connections"), "TPPS_MAX_CLIENT_CONNECTIONS");
}

TEST(JUnit, EscapesAndCounts) {
  EXPECT_EQ(xml_escape("a&<b>\"'"), "a&amp;&lt;b&gt;&quot;&apos;");
  EXPECT_EQ(xml_escape("\xff"), "\xEF\xBF\xBD");            // not UTF-8
  EXPECT_EQ(xml_escape("\xC0\xAF"), "\xEF\xBF\xBD\xEF\xBF\xBD");  // overlong '/'
  EXPECT_EQ(xml_escape("\x01"), "\xEF\xBF\xBD");            // a control character
  EXPECT_EQ(xml_escape("\xC3\xA9"), "\xC3\xA9");            // é stays
  JUnitSuite suite;
  suite.name = "s";
  suite.cases.push_back({"ok", "c", "", 0.5, JUnitCase::Outcome::Passed, "", "", ""});
  suite.cases.push_back({"bad", "c", "", 0.25, JUnitCase::Outcome::Failure, "mismatch", "max error 1", "d"});
  suite.cases.push_back({"err", "c", "", 0, JUnitCase::Outcome::Error, "invalid_scene", "x", ""});
  const std::string xml = junit_xml(suite);
  EXPECT_NE(xml.find("tests=\"3\" failures=\"1\" errors=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<failure message=\"max error 1\" type=\"mismatch\">d</failure>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<testcase name=\"ok\" classname=\"c\" time=\"0.500\"/>"), std::string::npos) << xml;
}

TEST(TermStyle, NoColorWins) {
  EXPECT_EQ(paint("PASS", Colour::Green, false), "PASS");
  EXPECT_EQ(paint("FAIL", Colour::Red, true), "\033[31mFAIL\033[0m");
  ::setenv("NO_COLOR", "1", 1);
  EXPECT_FALSE(colour_enabled(1));
  ::unsetenv("NO_COLOR");
}
