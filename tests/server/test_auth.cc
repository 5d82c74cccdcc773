// Bearer-token authentication (server/auth.h): the token file, and a call without credentials.
// (Calls with a right or a wrong token go through a real graindemd: tests/e2e.)
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <fstream>

#include "server/auth.h"
#include "tests/support/test_dir.h"

namespace graindem::server {
namespace {

TEST(BearerAuth, ReadsTheTokenFileWithoutSurroundingWhiteSpace) {
  const auto dir = testing::FreshTestDir("graindem-auth-");
  const std::string path = (dir / "token").string();
  std::ofstream(path) << "  s3cret-token \n\n";
  StatusOr<BearerAuth> auth = BearerAuth::FromFile(path);
  ASSERT_TRUE(auth.ok()) << auth.status().message();
  EXPECT_TRUE(auth->enabled());
}

TEST(BearerAuth, AnEmptyOrMissingTokenFileIsRefusedNamingTheFlag) {
  const auto dir = testing::FreshTestDir("graindem-auth-");
  const std::string empty = (dir / "empty").string();
  std::ofstream(empty) << " \t\n";
  StatusOr<BearerAuth> a = BearerAuth::FromFile(empty);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(a.status().message().find("--token-file"), std::string::npos);
  EXPECT_NE(a.status().message().find("empty"), std::string::npos);
  StatusOr<BearerAuth> b = BearerAuth::FromFile((dir / "missing").string());
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.status().message().find("--token-file: cannot read"), std::string::npos);
}

TEST(BearerAuth, WithoutATokenEveryCallIsAllowedWithOneACallWithoutMetadataIsNot) {
  const grpc::CallbackServerContext context;  // no client metadata
  EXPECT_FALSE(BearerAuth().enabled());
  EXPECT_TRUE(BearerAuth().Check(&context).ok());
  const grpc::Status s = BearerAuth("s3cret").Check(&context);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_NE(s.error_message().find("authorization"), std::string::npos);
}

}  // namespace
}  // namespace graindem::server
