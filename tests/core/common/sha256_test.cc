#include "core/common/sha256.h"

#include <gtest/gtest.h>

#include <string>

namespace quadgrasp {
namespace {

// FIPS 180-2's test vectors.
TEST(Sha256, EmptyMessageHasTheStandardDigest) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256, AbcHasTheStandardDigest) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Sha256, AMillionAsHaveTheStandardDigestInOnePiece) {
  EXPECT_EQ(sha256_hex(std::string(1'000'000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, AMillionAsFedInPiecesOfEverySizeGiveTheSameDigest) {
  // Pieces of 1, 2, ... 9999 bytes: through the buffer, across its edge and past it.
  Sha256 sha;
  size_t fed = 0;
  for (size_t piece = 1; fed < 1'000'000; ++piece) {
    const size_t n = std::min(piece % 10'000, 1'000'000 - fed);
    sha.update(std::string(n, 'a'));
    fed += n;
  }
  EXPECT_EQ(sha.hex(), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, DigestBytesMatchTheHex) {
  const Sha256::Digest d = sha256("abc");
  EXPECT_EQ(to_hex(d.data(), d.size()), sha256_hex("abc"));
  EXPECT_EQ(d[0], 0xba);
  EXPECT_EQ(d[31], 0xad);
}

TEST(Sha256, RefusesUseAfterTheDigest) {
  Sha256 sha;
  sha.update("abc");
  (void)sha.hex();
  EXPECT_THROW(sha.update("d"), std::logic_error);
  EXPECT_THROW((void)sha.digest(), std::logic_error);
}

}  // namespace
}  // namespace quadgrasp
