// HKDF-SHA256 against RFC 5869's test vector 1, the session key's derivation, and the rules of
// SessionKeys (session_keys.h).
#include "rcc/executive/session_keys.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace rcc::executive {
namespace {

std::vector<uint8_t> from_hex(const std::string& hex) {
  std::vector<uint8_t> bytes;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    bytes.push_back(static_cast<uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16)));
  }
  return bytes;
}

MacKey long_term() {
  MacKey key{};
  for (std::size_t i = 0; i < key.size(); ++i) key[i] = static_cast<uint8_t>(i + 1);
  return key;
}

Nonce nonce_of(uint8_t first) {
  Nonce nonce{};
  nonce[0] = first;
  return nonce;
}

TEST(SessionKeysTest, HkdfMatchesRfc5869TestVector1) {
  const std::vector<uint8_t> ikm(22, 0x0b);
  const std::vector<uint8_t> salt = from_hex("000102030405060708090a0b0c");
  const std::vector<uint8_t> info = from_hex("f0f1f2f3f4f5f6f7f8f9");
  const std::vector<uint8_t> okm = from_hex(
      "3cb25f25faacd57a90434f64d0362f2a2d2d0a90cf1a5a4c5db02d56ecc4c5bf34007208d5b887185865");
  EXPECT_EQ(hkdf_sha256(salt, ikm, info, 42), okm);
}

TEST(SessionKeysTest, HkdfRefusesLengthsOutsideTheRfcsRange) {
  EXPECT_THROW(hkdf_sha256({1}, {2}, {}, 0), std::invalid_argument);
  EXPECT_THROW(hkdf_sha256({1}, {2}, {}, 255 * 32 + 1), std::invalid_argument);
}

TEST(SessionKeysTest, TheKeyDependsOnBothNoncesAndTheSession) {
  const MacKey key = derive_session_key(long_term(), 7, nonce_of(1), nonce_of(2));
  EXPECT_EQ(key, derive_session_key(long_term(), 7, nonce_of(1), nonce_of(2)));
  EXPECT_NE(key, derive_session_key(long_term(), 7, nonce_of(3), nonce_of(2)));
  EXPECT_NE(key, derive_session_key(long_term(), 7, nonce_of(1), nonce_of(3)));
  EXPECT_NE(key, derive_session_key(long_term(), 8, nonce_of(1), nonce_of(2)));
  EXPECT_NE(key, long_term());
}

TEST(SessionKeysTest, ANonceTravelsAsTwoBigEndianHalves) {
  Nonce nonce{};
  for (std::size_t i = 0; i < nonce.size(); ++i) nonce[i] = static_cast<uint8_t>(0xf0 + i);
  int64_t high = 0, low = 0;
  nonce_to_halves(nonce, high, low);
  EXPECT_EQ(static_cast<uint64_t>(high), 0xf0f1f2f3f4f5f6f7u);
  EXPECT_EQ(static_cast<uint64_t>(low), 0xf8f9fafbfcfdfeffu);
  EXPECT_EQ(nonce_from_halves(high, low), nonce);
}

TEST(SessionKeysTest, TheSameHelloGetsTheSameAnswerAndAnotherNonceIsRefused) {
  SessionKeys keys;
  const SessionKey* first = keys.open(long_term(), 7, nonce_of(1), 0);
  ASSERT_NE(first, nullptr);
  const SessionKey kept = *first;
  EXPECT_EQ(kept.key, derive_session_key(long_term(), 7, nonce_of(1), kept.executive_nonce));
  const SessionKey* again = keys.open(long_term(), 7, nonce_of(1), 0);
  ASSERT_NE(again, nullptr);
  EXPECT_EQ(again->executive_nonce, kept.executive_nonce);
  EXPECT_EQ(keys.open(long_term(), 7, nonce_of(9), 0), nullptr);  // never replaced
  EXPECT_EQ(keys.find(7)->key, kept.key);
  const SessionKey* other = keys.open(long_term(), 8, nonce_of(1), 0);
  ASSERT_NE(other, nullptr);
  EXPECT_NE(other->executive_nonce, kept.executive_nonce);  // the executive's nonce is fresh
  EXPECT_EQ(keys.find(9), nullptr);
}

TEST(SessionKeysTest, ABoundedNumberIsKeptAndTheOwnersKeyStays) {
  SessionKeys keys;
  ASSERT_NE(keys.open(long_term(), 1, nonce_of(1), 1), nullptr);
  for (int64_t session = 2; session <= 200; ++session) {
    ASSERT_NE(keys.open(long_term(), session, nonce_of(1), 1), nullptr);
  }
  EXPECT_EQ(keys.size(), SessionKeys::kMaxSessions);
  EXPECT_NE(keys.find(1), nullptr);    // the owner (keep)
  EXPECT_EQ(keys.find(2), nullptr);    // the oldest other made room
  EXPECT_NE(keys.find(200), nullptr);
}

}  // namespace
}  // namespace rcc::executive
