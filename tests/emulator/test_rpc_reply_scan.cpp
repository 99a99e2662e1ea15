// The allocation-free decoder of the per-tick Elite replies agrees with the full
// JSON parser on everything it takes, and leaves everything else to it.

#include <gtest/gtest.h>

#include "core/drivers/elite_rpc_client.hpp"
#include "core/drivers/elite_rpc_reply_scan.hpp"

namespace hrcscan::drivers {
namespace {

TEST(RpcReplyScan, TakesTheSimpleRepliesAsTheFullParserDoes) {
  for (const char* text : {R"({"id":42,"jsonrpc":"2.0","result":"true"})", R"({"jsonrpc":"2.0","result":true,"id":7})",
                           R"( { "id" : 3 , "result" : "1" , "jsonrpc" : "2.0" } )", R"({"id":9,"result":"0.25"})",
                           R"({"id":-1,"result":false})", R"({"id":5,"result":-12})", R"({"id":5,"result":"1e3"})"}) {
    RpcReply fast;
    ASSERT_TRUE(scan_simple_rpc_reply(text, fast)) << text;
    // The full parser, through a text the scanner refuses (an extra key), gives the same.
    nlohmann::json j = nlohmann::json::parse(text);
    j["zz_extra"] = 0;
    RpcReply full;
    std::string error;
    ASSERT_TRUE(parse_rpc_reply(j.dump(), full, error)) << error;
    EXPECT_EQ(fast.id, full.id) << text;
    EXPECT_EQ(fast.ok, full.ok) << text;
    EXPECT_EQ(fast.result, full.result) << text;
    EXPECT_TRUE(fast.error.empty());
  }
}

TEST(RpcReplyScan, LeavesEverythingElseToTheFullParser) {
  for (const char* text :
       {R"({"id":1,"error":{"code":-32000,"message":"target rejected"}})", R"({"id":1,"result":{"a":1}})",
        R"({"id":1,"result":"[1,2]"})", R"({"id":1,"result":"tr\u0075e"})", R"({"id":1,"id":2,"result":true})",
        R"({"id":1.5,"result":true})", R"({"id":1,"result":"01"})", R"({"id":1,"result":"inf"})",
        R"({"id":1,"result":nan})", R"({"id":1,"result":true} x)", R"({"id":1})", R"({"result":true})",
        R"({"id":1,"result":true)", R"({"id":1,"result":"true)", R"({"id":99999999999999999999,"result":true})", ""}) {
    RpcReply r;
    EXPECT_FALSE(scan_simple_rpc_reply(text, r)) << text;
  }
  // And the full parser still decodes an error reply through parse_rpc_reply.
  RpcReply r;
  std::string error;
  ASSERT_TRUE(parse_rpc_reply(R"({"id":1,"error":{"code":-32000,"message":"target rejected"}})", r, error));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "target rejected");
}

}  // namespace
}  // namespace hrcscan::drivers
