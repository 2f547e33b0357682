// HMAC-SHA256 of messages and the key file rules (message_auth.h); gaps in seqs (seq_gaps.h).
#include "rcc/executive/message_auth.h"
#include "rcc/executive/seq_gaps.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rcc::executive {
namespace {

MacKey counting_key() {
  MacKey key{};
  for (std::size_t i = 0; i < key.size(); ++i) key[i] = static_cast<uint8_t>(i);
  return key;
}

std::string hex(const Mac& mac) {
  std::string out;
  char two[3];
  for (uint8_t b : mac) {
    std::snprintf(two, sizeof two, "%02x", b);
    out += two;
  }
  return out;
}

// A directory only its owner can write (the key file rules refuse one others can: /tmp is).
std::string private_dir(mode_t mode = 0700) {
  const std::string dir = ::testing::TempDir() + "rcc-key-test-" + std::to_string(::getpid());
  ::mkdir(dir.c_str(), 0700);
  ::chmod(dir.c_str(), mode);
  return dir + "/";
}

std::string write_file(const std::string& name, const std::string& content, mode_t mode) {
  const std::string path = private_dir() + name;
  std::remove(path.c_str());
  std::ofstream(path) << content;
  ::chmod(path.c_str(), mode);
  return path;
}

TEST(MessageAuthTest, HmacMatchesAnIndependentComputation) {
  // python3 hmac.new(bytes(range(32)), b"rcc executive", sha256); also `openssl dgst -mac HMAC`.
  const std::string text = "rcc executive";
  EXPECT_EQ(hex(hmac_sha256(counting_key(), reinterpret_cast<const uint8_t*>(text.data()), text.size())),
            "49b7a1735984783cb6e339fffe74f7b10d486a5540bf5d41df6325f6e2926e3c");
}

TEST(MessageAuthTest, TrailingMacVerifiesOnlyTheUntouchedMessage) {
  const MacKey key = counting_key();
  std::vector<uint8_t> message = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  const Mac mac = hmac_sha256(key, message.data(), message.size());
  message.insert(message.end(), mac.begin(), mac.end());
  EXPECT_TRUE(verify_trailing_mac(key, message.data(), message.size()));
  EXPECT_FALSE(trailing_mac_is_zero(message.data(), message.size()));
  for (std::size_t i = 0; i < message.size(); ++i) {  // any one flipped bit fails
    message[i] ^= 0x10;
    EXPECT_FALSE(verify_trailing_mac(key, message.data(), message.size())) << i;
    message[i] ^= 0x10;
  }
  MacKey other = key;
  other[0] ^= 1;
  EXPECT_FALSE(verify_trailing_mac(other, message.data(), message.size()));
  EXPECT_FALSE(verify_trailing_mac(key, message.data(), kMacBytes));  // nothing signed
  EXPECT_FALSE(verify_trailing_mac(key, nullptr, 0));
  std::vector<uint8_t> zero(40, 0);
  EXPECT_TRUE(trailing_mac_is_zero(zero.data(), zero.size()));
  EXPECT_FALSE(verify_trailing_mac(key, zero.data(), zero.size()));
}

TEST(MessageAuthTest, KeyFileRules) {
  const std::string good(64, 'a');
  EXPECT_EQ(load_key(write_file("good.key", good + "\n", 0600))[0], 0xaa);
  EXPECT_THAT([&] { load_key(write_file("open.key", good, 0644)); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr("chmod 600")));
  EXPECT_THAT([&] { load_key(write_file("short.key", "abcd", 0600)); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr("exactly 64 hex digits")));
  EXPECT_THAT([&] { load_key(write_file("nothex.key", std::string(64, 'g'), 0600)); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr("not 64 hex digits")));
  EXPECT_THAT([&] { load_key(private_dir() + "missing.key"); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr("rcc keygen")));
  // A 0600 key in a directory others can write: anyone could replace it (as ssh refuses).
  const std::string key_path = write_file("in-open-dir.key", good, 0600);
  private_dir(0777);
  EXPECT_THAT([&] { load_key(key_path); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr("chmod go-w")));
  private_dir(0700);
  EXPECT_EQ(load_key(key_path)[0], 0xaa);
}

TEST(SeqGapsTest, SkippedSeqsOpenGapsAndAReSendClosesThem) {
  SeqGaps gaps;
  gaps.observe(7, 1);
  gaps.observe(7, 2);
  EXPECT_EQ(gaps.gaps(), 0);
  gaps.observe(7, 5);  // 3 and 4 lost
  EXPECT_EQ(gaps.gaps(), 2);
  EXPECT_EQ(gaps.open(), 2);
  gaps.observe(7, 4);  // its re-send
  EXPECT_EQ(gaps.recovered(), 1);
  EXPECT_EQ(gaps.open(), 1);
  gaps.observe(7, 4);  // again: nothing more
  EXPECT_EQ(gaps.recovered(), 1);
  gaps.observe(9, 3);  // another session starts at 3: 1 and 2 lost
  EXPECT_EQ(gaps.gaps(), 4);
  EXPECT_EQ(gaps.open(), 3);
}

TEST(SeqGapsTest, HugeJumpsAndManySessionsStayBounded) {
  SeqGaps gaps;
  gaps.observe(1, int64_t{1} << 62);
  EXPECT_EQ(gaps.gaps(), (int64_t{1} << 62) - 1);
  EXPECT_EQ(gaps.open(), static_cast<int64_t>(SeqGaps::kMaxOpenPerSession));
  EXPECT_EQ(gaps.unrecoverable(), gaps.gaps() - gaps.open());
  gaps.observe(1, INT64_MAX);
  EXPECT_EQ(gaps.gaps(), INT64_MAX - 2);
  gaps.observe(3, INT64_MAX);  // saturates, no overflow
  EXPECT_EQ(gaps.gaps(), INT64_MAX);
  for (int64_t s = 2; s < 100; ++s) gaps.observe(s, 2);
  EXPECT_LE(gaps.open(), static_cast<int64_t>(SeqGaps::kMaxSessions));
  gaps.observe(5, -3);  // ignored
}

TEST(SeqGapsTest, ReceiveDropsAreReadable) { EXPECT_GE(udp_receive_drops(), 0); }

}  // namespace
}  // namespace rcc::executive
