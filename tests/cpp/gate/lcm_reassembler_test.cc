// LCM's framing as the supervisor's own receiver reads it (udpm_receiver.h): short messages,
// fragments in any order, junk and half-sent messages, each accounted for.
#include "rcc/gate/udpm_receiver.h"

#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace rcc::gate {
namespace {

using Bytes = std::vector<uint8_t>;

struct Recorder : LcmReassembler::Sink {
  std::vector<std::pair<std::string, Bytes>> messages;
  std::vector<std::string> incompletes;
  bool wants(const std::string& channel) override { return channel != "OTHER"; }
  void message(const std::string& channel, const uint8_t* data, std::size_t size) override {
    messages.emplace_back(channel, Bytes(data, data + size));
  }
  void incomplete(const std::string& channel) override { incompletes.push_back(channel); }
};

void put32(Bytes& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<uint8_t>(v >> shift));
}

void put16(Bytes& out, uint16_t v) {
  out.push_back(static_cast<uint8_t>(v >> 8));
  out.push_back(static_cast<uint8_t>(v));
}

Bytes short_packet(const std::string& channel, const Bytes& payload) {
  Bytes out;
  put32(out, 0x4c433032);
  put32(out, 7);
  out.insert(out.end(), channel.begin(), channel.end());
  out.push_back(0);
  out.insert(out.end(), payload.begin(), payload.end());
  return out;
}

// Fragment `number` of `count` of a message of `total` bytes (fragment 0 carries the channel).
Bytes fragment(uint32_t seq, uint32_t total, uint32_t offset, uint16_t number, uint16_t count,
               const std::string& channel, const Bytes& data) {
  Bytes out;
  put32(out, 0x4c433033);
  put32(out, seq);
  put32(out, total);
  put32(out, offset);
  put16(out, number);
  put16(out, count);
  if (number == 0) {
    out.insert(out.end(), channel.begin(), channel.end());
    out.push_back(0);
  }
  out.insert(out.end(), data.begin(), data.end());
  return out;
}

void feed(LcmReassembler& r, const Bytes& packet, Recorder& sink, uint64_t sender = 1) {
  r.feed(packet.data(), packet.size(), sender, sink);
}

TEST(LcmReassembler, AShortMessageOfAWantedChannelComesOutAtOnce) {
  LcmReassembler r;
  Recorder sink;
  feed(r, short_packet("TRUTH", {1, 2, 3}), sink);
  feed(r, short_packet("OTHER", {4}), sink);
  ASSERT_EQ(sink.messages.size(), 1u);
  EXPECT_EQ(sink.messages[0], std::make_pair(std::string("TRUTH"), Bytes{1, 2, 3}));
  EXPECT_EQ(r.not_lcm(), 0u);
}

TEST(LcmReassembler, FragmentsJoinInAnyOrderAfterTheFirstAndDuplicatesCountOnce) {
  LcmReassembler r;
  Recorder sink;
  feed(r, fragment(9, 6, 0, 0, 3, "IMAGE", {1, 2}), sink);
  feed(r, fragment(9, 6, 4, 2, 3, "", {5, 6}), sink);
  feed(r, fragment(9, 6, 4, 2, 3, "", {5, 6}), sink);
  EXPECT_TRUE(sink.messages.empty());
  feed(r, fragment(9, 6, 2, 1, 3, "", {3, 4}), sink);
  ASSERT_EQ(sink.messages.size(), 1u);
  EXPECT_EQ(sink.messages[0], std::make_pair(std::string("IMAGE"), Bytes{1, 2, 3, 4, 5, 6}));
  feed(r, fragment(9, 6, 2, 1, 3, "", {3, 4}), sink);  // late: its message is done
  EXPECT_EQ(sink.messages.size(), 1u);
}

TEST(LcmReassembler, JunkIsCountedAndAnUnfinishedMessageIsReportedWhenItMakesRoom) {
  LcmReassembler r;
  Recorder sink;
  feed(r, Bytes{1, 2, 3}, sink);
  feed(r, Bytes(40, 0xee), sink);
  Bytes no_nul = short_packet("X", {});
  no_nul.pop_back();
  feed(r, no_nul, sink);
  feed(r, fragment(1, 4, 10, 0, 2, "TRUTH", {1, 2}), sink);  // outside its message
  EXPECT_EQ(r.not_lcm(), 4u);
  for (uint32_t seq = 100; seq < 100 + LcmReassembler::kMaxPartial + 1; ++seq) {
    feed(r, fragment(seq, 4, 0, 0, 2, "TRUTH", {1, 2}), sink);
  }
  EXPECT_EQ(sink.incompletes, std::vector<std::string>{"TRUTH"});
  feed(r, fragment(200, LcmReassembler::kMaxMessageBytes + 1, 0, 0, 2, "TRUTH", {1}), sink);
  EXPECT_EQ(sink.incompletes.size(), 2u);
  EXPECT_TRUE(sink.messages.empty());
}

}  // namespace
}  // namespace rcc::gate
