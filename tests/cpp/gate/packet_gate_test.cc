// The supervisor's checks of a message from the executive (packet_gate.h): length and
// fingerprint first, then the mac of the channel's key.
#include "rcc/gate/packet_gate.h"

#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "test_keys.h"

namespace rcc::gate {
namespace {

using executive::MacKey;
using test_keys::key_of;

constexpr Fingerprint kFingerprint{1, 2, 3, 4, 5, 6, 7, 8};

// The fingerprint, 8 bytes of utime, the session id, a payload, a wall_utime and the mac.
std::vector<uint8_t> message(uint8_t session_byte, const MacKey* key) {
  std::vector<uint8_t> bytes(kFingerprint.begin(), kFingerprint.end());
  bytes.resize(kSessionIdOffset, 0);
  bytes.insert(bytes.end(), 8, session_byte);
  bytes.insert(bytes.end(), 20, 0xab);
  bytes.insert(bytes.end(), 8, 0);  // wall_utime
  const std::size_t signed_size = bytes.size();
  bytes.resize(signed_size + executive::kMacBytes, 0);
  if (key != nullptr) {
    const executive::Mac mac = executive::hmac_sha256(*key, bytes.data(), signed_size);
    std::memcpy(bytes.data() + signed_size, mac.data(), mac.size());
  }
  return bytes;
}

Verdict verdict(const Rule& rule, const Keys& keys, const std::vector<uint8_t>& bytes) {
  return check(rule, keys, bytes.data(), bytes.size());
}

const MacKey kLongTerm = key_of(1);
const MacKey kSession = key_of(100);

TEST(PacketGate, JunkOfAnySizeOrFingerprintIsMalformedBeforeAnyMac) {
  const Rule rule{kFingerprint, false, false};
  const Keys keys{kLongTerm, std::nullopt};
  EXPECT_EQ(check(rule, keys, nullptr, 0), Verdict::kMalformed);
  std::vector<uint8_t> short_one(kFingerprint.begin(), kFingerprint.end());
  short_one.resize(kSignedTailBytes, 0);
  EXPECT_EQ(verdict(rule, keys, short_one), Verdict::kMalformed);
  std::vector<uint8_t> other_type = message(1, &kLongTerm);
  other_type[0] ^= 0xff;
  EXPECT_EQ(verdict(rule, keys, other_type), Verdict::kMalformed);
}

TEST(PacketGate, TelemetryNeedsTheLongTermKeysMac) {
  const Rule rule{kFingerprint, false, false};
  const Keys keys{kLongTerm, kSession};
  EXPECT_EQ(verdict(rule, keys, message(1, &kLongTerm)), Verdict::kPass);
  EXPECT_EQ(verdict(rule, keys, message(1, &kSession)), Verdict::kForged);
  EXPECT_EQ(verdict(rule, keys, message(1, nullptr)), Verdict::kForged);
  std::vector<uint8_t> tampered = message(1, &kLongTerm);
  tampered[30] ^= 0x01;
  EXPECT_EQ(verdict(rule, keys, tampered), Verdict::kForged);
}

TEST(PacketGate, SessionAnswersNeedTheSessionKeyOnceThereIsOne) {
  const Rule rule{kFingerprint, true, true};
  const Keys before{kLongTerm, std::nullopt};
  EXPECT_EQ(verdict(rule, before, message(1, &kLongTerm)), Verdict::kPass);
  const Keys after{kLongTerm, kSession};
  EXPECT_EQ(verdict(rule, after, message(1, &kSession)), Verdict::kPass);
  EXPECT_EQ(verdict(rule, after, message(1, &kLongTerm)), Verdict::kLongTermKey);
  EXPECT_EQ(verdict(rule, after, message(1, nullptr)), Verdict::kForged);
  // An answer to no session (session id 0) stays the long-term key's.
  EXPECT_EQ(verdict(rule, after, message(0, &kLongTerm)), Verdict::kPass);
  EXPECT_EQ(verdict(rule, after, message(0, &kSession)), Verdict::kForged);
  const Rule observations{kFingerprint, true, false};
  EXPECT_EQ(verdict(observations, after, message(0, &kLongTerm)), Verdict::kLongTermKey);
}

TEST(PacketGate, WithoutAKeyOnlyTheShapeIsChecked) {
  const Rule rule{kFingerprint, true, true};
  EXPECT_EQ(verdict(rule, Keys{}, message(1, nullptr)), Verdict::kPass);
  EXPECT_EQ(verdict(Rule{}, Keys{kLongTerm, std::nullopt}, {0x00}), Verdict::kPass);  // no rule
  EXPECT_STREQ(reason(Verdict::kLongTermKey), "long_term_key");
  EXPECT_STREQ(reason(Verdict::kMalformed), "malformed");
  EXPECT_STREQ(reason(Verdict::kForged), "forged");
}

}  // namespace
}  // namespace rcc::gate
