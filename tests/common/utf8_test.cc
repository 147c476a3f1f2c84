#include "beamguide/common/utf8.h"

#include <gtest/gtest.h>

namespace beamguide {
namespace {

TEST(Utf8, FindsTheFirstByteThatIsNotUtf8) {
  EXPECT_EQ(Utf8ErrorAt(""), std::string::npos);
  EXPECT_EQ(Utf8ErrorAt("plain ascii"), std::string::npos);
  EXPECT_EQ(Utf8ErrorAt("\xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"), std::string::npos);  // été € and an emoji
  EXPECT_EQ(Utf8ErrorAt("ab\xff"), 2u);            // never a lead byte
  EXPECT_EQ(Utf8ErrorAt("ab\x80" "c"), 2u);        // a continuation with no lead
  EXPECT_EQ(Utf8ErrorAt("a\xc3"), 1u);             // cut short at the end
  EXPECT_EQ(Utf8ErrorAt("a\xe2\x82" "b"), 1u);     // a three-byte sequence missing its last byte
  EXPECT_EQ(Utf8ErrorAt("\xe2\x82\xac\xe2"), 3u);  // the second of two is cut short
}

}  // namespace
}  // namespace beamguide
