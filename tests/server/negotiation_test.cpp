// The pieces of HTTP caching and content negotiation, without a server: Accept with
// q-values (RFC 9110 §12.5.1), If-None-Match lists and weak comparison (§13.1.2), strong
// ETags, and the base64url scene of GET /v1/render.
#include <gtest/gtest.h>

#include "server/accept.h"
#include "server/base64url.h"
#include "server/conditional.h"

namespace tpps::server {
namespace {

const std::vector<std::string> kImages = {"image/png", "image/x-exr"};

std::optional<std::string> pick(const char* accept) { return negotiate(std::string(accept), kImages); }

TEST(Accept, ParsesRangesAndQualities) {
  const auto r = parse_accept("image/png;q=0.5, IMAGE/*; q=0.1 ,*/*;q=0, text/html;level=1, bogus, a/b;q=2");
  ASSERT_EQ(r.size(), 4u);  // "bogus" is not type/subtype; q=2 is not a qvalue
  EXPECT_EQ(r[0].type, "image");
  EXPECT_EQ(r[0].subtype, "png");
  EXPECT_DOUBLE_EQ(r[0].q, 0.5);
  EXPECT_EQ(r[1].subtype, "*");
  EXPECT_DOUBLE_EQ(r[1].q, 0.1);
  EXPECT_DOUBLE_EQ(r[2].q, 0.0);
  EXPECT_EQ(r[3].parameters, std::vector<std::string>{"level=1"});
  EXPECT_TRUE(parse_accept("*/png, image/png;q=0.1234, image/png;q=1.5").empty());
}

TEST(Accept, MostSpecificRangeGivesTheQuality) {
  const auto r = parse_accept("*/*;q=0.3, image/*;q=0.6, image/png");
  EXPECT_DOUBLE_EQ(quality(r, "image/png"), 1.0);
  EXPECT_DOUBLE_EQ(quality(r, "image/x-exr"), 0.6);
  EXPECT_DOUBLE_EQ(quality(r, "application/json"), 0.3);
  EXPECT_DOUBLE_EQ(quality(parse_accept("image/png;q=0, */*"), "image/png"), 0.0);  // the exact range wins
  EXPECT_DOUBLE_EQ(quality(parse_accept("image/png;charset=x"), "image/png"), 0.0);  // a parameter ours lack
}

TEST(Accept, NegotiatesPngOrExrOrNothing) {
  EXPECT_EQ(negotiate(std::nullopt, kImages), "image/png");  // no Accept: the default
  EXPECT_EQ(pick(""), "image/png");
  EXPECT_EQ(pick("*/*"), "image/png");
  EXPECT_EQ(pick("image/*"), "image/png");  // a tie: the server's order
  EXPECT_EQ(pick("image/x-exr"), "image/x-exr");
  EXPECT_EQ(pick("image/png;q=0, image/x-exr"), "image/x-exr");  // the substring match gave PNG
  EXPECT_EQ(pick("image/png;q=0.4, image/x-exr;q=0.5"), "image/x-exr");
  EXPECT_EQ(pick("image/*;q=0.2, image/x-exr;q=0.1"), "image/png");
  EXPECT_EQ(pick("text/html,application/xhtml+xml,image/avif,image/webp,*/*;q=0.8"), "image/png");  // a browser
  EXPECT_EQ(pick("application/json"), std::nullopt);  // 406
  EXPECT_EQ(pick("image/*;q=0"), std::nullopt);
  EXPECT_EQ(pick("*/*;q=0"), std::nullopt);
  EXPECT_EQ(pick("garbage"), "image/png");  // nothing parses: as if absent
}

TEST(IfNoneMatch, ListsStarAndWeakComparison) {
  const std::string tag = "\"0123abcd\"";
  EXPECT_TRUE(if_none_match(tag, tag));
  EXPECT_TRUE(if_none_match("*", tag));
  EXPECT_TRUE(if_none_match(" \"x\", W/\"0123abcd\" ", tag));
  EXPECT_TRUE(if_none_match("\"a,b\",\"0123abcd\"", tag));  // a comma inside a tag
  EXPECT_FALSE(if_none_match("\"0123abc\"", tag));
  EXPECT_FALSE(if_none_match("\"0123abcd", tag));
  EXPECT_FALSE(if_none_match("0123abcd", tag));
  EXPECT_FALSE(if_none_match("X/\"0123abcd\"", tag));
  EXPECT_FALSE(if_none_match("", tag));
  EXPECT_FALSE(if_none_match("\"*\"", tag));
}

TEST(StrongEtag, QuotedAndSensitiveToEveryByte) {
  const std::string a = strong_etag("scene-a"), b = strong_etag("scene-b");
  EXPECT_EQ(a.size(), 34u);
  EXPECT_EQ(a.front(), '"');
  EXPECT_EQ(a.back(), '"');
  EXPECT_NE(a, b);
  EXPECT_EQ(a, strong_etag("scene-a"));
}

TEST(Base64Url, RoundTripsAndRejectsOtherAlphabets) {
  const std::string json = R"({"solids":[{"preset":"tetrahedron"}]}?>)";
  const std::string encoded = base64url_encode(json);
  EXPECT_EQ(encoded.find_first_of("+/="), std::string::npos);
  EXPECT_EQ(base64url_decode(encoded), json);
  EXPECT_EQ(base64url_decode("eyJhIjoxfQ"), "{\"a\":1}");
  EXPECT_EQ(base64url_decode("eyJhIjoxfQ=="), "{\"a\":1}");  // padding allowed
  EXPECT_EQ(base64url_decode(""), "");
  EXPECT_EQ(base64url_decode("eyJhIjoxfQ+"), std::nullopt);  // base64, not base64url
  EXPECT_EQ(base64url_decode("ey=J"), std::nullopt);
  EXPECT_EQ(base64url_decode("e"), std::nullopt);  // no encoding is 1 mod 4 long
}

}  // namespace
}  // namespace tpps::server
