// server/service/store_address.h: the --store URL forms, and the refusals that name the flag.
#include "server/service/store_address.h"

#include <gtest/gtest.h>

namespace quadgrasp::server {
namespace {

TEST(StoreAddress, ReadsHostPortAndDatabase) {
  const StoreAddress a = parse_store_address("redis://cache.internal:6380/3");
  EXPECT_EQ(a.host, "cache.internal");
  EXPECT_EQ(a.port, 6380);
  EXPECT_EQ(a.db, 3);
  EXPECT_FALSE(a.unix_socket());
  EXPECT_EQ(a.describe(), "redis://cache.internal:6380/3");
}

TEST(StoreAddress, DefaultsThePortAndDatabase) {
  const StoreAddress a = parse_store_address("redis://redis");
  EXPECT_EQ(a.port, 6379);
  EXPECT_EQ(a.db, 0);
  EXPECT_EQ(parse_store_address("redis://redis/").db, 0);
}

TEST(StoreAddress, ReadsBracketedIpv6) {
  const StoreAddress a = parse_store_address("redis://[::1]:7000/1");
  EXPECT_EQ(a.host, "::1");
  EXPECT_EQ(a.port, 7000);
  EXPECT_EQ(a.describe(), "redis://[::1]:7000/1");
}

TEST(StoreAddress, ReadsUnixSockets) {
  const StoreAddress a = parse_store_address("unix:///run/redis/redis.sock?db=2");
  EXPECT_TRUE(a.unix_socket());
  EXPECT_EQ(a.socket_path, "/run/redis/redis.sock");
  EXPECT_EQ(a.db, 2);
  EXPECT_EQ(parse_store_address("unix:///tmp/r.sock").db, 0);
}

TEST(StoreAddress, RefusesWhatItCannotUseNamingTheFlag) {
  for (const char* bad :
       {"", "http://redis:6379", "redis://", "redis://:6379", "redis://h:0", "redis://h:65536",
        "redis://h:12x", "redis://h/db", "redis://user:secret@h:6379", "redis://[::1",
        "unix://relative.sock", "unix:///tmp/r.sock?database=1", "unix:///tmp/r.sock?db=-1"}) {
    try {
      parse_store_address(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--store"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace quadgrasp::server
