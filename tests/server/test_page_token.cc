// ListJobs page tokens (server/page_token.h): a token reads back to the position it encodes,
// and anything else a client might send is refused rather than misread.
#include <gtest/gtest.h>

#include "server/page_token.h"

namespace graindem::server {
namespace {

TEST(PageToken, ReadsBackThePositionItEncodes) {
  const PagePosition p{1765900000123, "jobs/job-0123456789ab"};
  PagePosition back;
  ASSERT_TRUE(DecodePageToken(EncodePageToken(p), &back));
  EXPECT_EQ(back.create_time_unix_ms, p.create_time_unix_ms);
  EXPECT_EQ(back.name, p.name);
  // A name with the separator in it survives too (only the first '|' after the time counts).
  ASSERT_TRUE(DecodePageToken(EncodePageToken({0, "jobs/a|b"}), &back));
  EXPECT_EQ(back.create_time_unix_ms, 0);
  EXPECT_EQ(back.name, "jobs/a|b");
}

TEST(PageToken, IsOpaqueLowerCaseHex) {
  const std::string token = EncodePageToken({42, "jobs/x"});
  EXPECT_EQ(token.size(), 2 * std::string("v1|42|jobs/x").size());
  EXPECT_EQ(token.find_first_not_of("0123456789abcdef"), std::string::npos);
}

TEST(PageToken, RefusesWhatItDidNotWrite) {
  PagePosition p;
  EXPECT_FALSE(DecodePageToken("abc", &p));          // odd length
  EXPECT_FALSE(DecodePageToken("zz", &p));           // not hex
  EXPECT_FALSE(DecodePageToken("7631", &p));         // "v1" without the rest
  // "v2|1|jobs/x": another version.
  std::string v2 = EncodePageToken({1, "jobs/x"});
  v2[3] = '2';
  EXPECT_FALSE(DecodePageToken(v2, &p));
  // "v1|12a|jobs/x": the time is not a number.
  const std::string plain = "v1|12a|jobs/x";
  std::string hex;
  for (unsigned char c : plain) {
    const char* digits = "0123456789abcdef";
    hex += digits[c >> 4];
    hex += digits[c & 15];
  }
  EXPECT_FALSE(DecodePageToken(hex, &p));
  EXPECT_FALSE(DecodePageToken(std::string(514, 'a'), &p));  // longer than any token written
}

}  // namespace
}  // namespace graindem::server
