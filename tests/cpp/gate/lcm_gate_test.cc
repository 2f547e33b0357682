// The supervisor's LCM receive path (lcm_gate.h) over in-process LCM (memq://): junk and
// forgeries are counted per channel and never returned; authentic messages are, in order.
#include "rcc/gate/lcm_gate.h"

#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_keys.h"

namespace rcc::gate {
namespace {

using executive::MacKey;
using test_keys::key_of;

constexpr Fingerprint kLinkFingerprint{9, 8, 7, 6, 5, 4, 3, 2};

std::vector<uint8_t> signed_message(uint8_t payload, const MacKey& key) {
  std::vector<uint8_t> bytes(kLinkFingerprint.begin(), kLinkFingerprint.end());
  bytes.insert(bytes.end(), 40, payload);
  const executive::Mac mac = executive::hmac_sha256(key, bytes.data(), bytes.size());
  bytes.insert(bytes.end(), mac.begin(), mac.end());
  return bytes;
}

void publish(LcmGate& gate, const std::string& channel, const std::vector<uint8_t>& bytes) {
  ASSERT_EQ(gate.publish(channel, bytes.data(), bytes.size()), 0);
}

TEST(LcmGate, ReturnsOnlyWhatPassesAndCountsTheRestPerChannel) {
  LcmGate gate("memq://");
  const MacKey key = key_of(3);
  gate.set_keys(Keys{key, std::nullopt});
  gate.open("TRUTH", Rule{kLinkFingerprint, false, false});
  gate.open("RAW", Rule{});
  publish(gate, "TRUTH", {1, 2, 3});                        // junk
  publish(gate, "TRUTH", signed_message(5, key_of(50)));    // another key
  publish(gate, "TRUTH", signed_message(6, key));           // authentic
  publish(gate, "RAW", {4, 5});                             // no rule: passes as it is
  std::vector<LcmGate::Delivery> got;
  for (int i = 0; i < 10 && got.size() < 2; ++i) {
    LcmGate::Batch batch = gate.wait(0);
    ASSERT_GE(batch.status, 0);
    for (auto& d : batch.messages) got.push_back(std::move(d));
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].key, "TRUTH");
  EXPECT_EQ(got[0].data, signed_message(6, key));
  EXPECT_EQ(got[1].channel, "RAW");
  const LcmGate::DropCounts drops = gate.drops();
  EXPECT_EQ(drops.at("TRUTH").at("malformed"), 1u);
  EXPECT_EQ(drops.at("TRUTH").at("forged"), 1u);
  EXPECT_EQ(drops.count("RAW"), 0u);
}

TEST(LcmGate, AWaitWithNothingToHandleTimesOutAndAClosedKeyGetsNothing) {
  LcmGate gate("memq://");
  gate.open("A", Rule{});
  EXPECT_EQ(gate.wait(5).status, 0);
  publish(gate, "A", {1});
  gate.close("A");
  EXPECT_TRUE(gate.wait(0).messages.empty());
}

}  // namespace
}  // namespace rcc::gate
