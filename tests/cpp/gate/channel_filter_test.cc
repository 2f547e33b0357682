// The kernel's LCM channel filter (channel_filter.h) on a real UDP socket over loopback: a short
// message comes through on a wanted channel only, by its exact name; fragments, packets that are
// not LCM's and runts come through for the receiver to count; a new filter replaces the last.
#include "rcc/gate/channel_filter.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace rcc::gate {
namespace {

std::string short_message(const std::string& channel, const std::string& payload = "payload") {
  std::string bytes = "LC02";
  bytes += std::string("\0\0\0\7", 4);  // sequence number
  bytes += channel;
  bytes.push_back('\0');
  return bytes + payload;
}

std::string fragment(uint16_t number) {
  std::string bytes = "LC03";
  bytes += std::string("\0\0\0\1" "\0\0\0\x10" "\0\0\0\0", 12);  // seq, size, offset
  bytes.push_back('\0');
  bytes.push_back(static_cast<char>(number));
  bytes += std::string("\0\2", 2);  // of 2
  return bytes + "data";
}

class LoopbackPair : public ::testing::Test {
 protected:
  void SetUp() override {
    receiver_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sender_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    address_.sin_family = AF_INET;
    address_.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::bind(receiver_, reinterpret_cast<sockaddr*>(&address_), sizeof address_), 0);
    socklen_t length = sizeof address_;
    ASSERT_EQ(::getsockname(receiver_, reinterpret_cast<sockaddr*>(&address_), &length), 0);
  }
  void TearDown() override {
    ::close(receiver_);
    ::close(sender_);
  }
  // Sends `datagrams` in order, then a marker that always passes; returns what arrived before it.
  std::vector<std::string> through(const std::vector<std::string>& datagrams) {
    const std::string marker = "not LCM: the end";
    for (const std::string& d : datagrams) send(d);
    send(marker);
    std::vector<std::string> got;
    char buffer[2048];
    pollfd ready{receiver_, POLLIN, 0};
    while (::poll(&ready, 1, 2000) == 1) {
      const ssize_t n = ::recv(receiver_, buffer, sizeof buffer, 0);
      if (n < 0) break;
      const std::string datagram(buffer, static_cast<std::size_t>(n));
      if (datagram == marker) return got;
      got.push_back(datagram);
    }
    ADD_FAILURE() << "the marker never came";
    return got;
  }
  void send(const std::string& d) {
    ASSERT_EQ(::sendto(sender_, d.data(), d.size(), 0, reinterpret_cast<sockaddr*>(&address_), sizeof address_),
              static_cast<ssize_t>(d.size()));
  }
  int receiver_ = -1;
  int sender_ = -1;
  sockaddr_in address_{};
};

TEST_F(LoopbackPair, AShortMessagePassesOnAWantedChannelByItsExactNameOnly) {
  ASSERT_TRUE(attach_filter(receiver_, lcm_channel_filter({"RCC_COMMAND", "RCC_HEARTBEAT_SUPERVISOR"})));
  const std::vector<std::string> got =
      through({short_message("RCC_COMMAND"), short_message("RCC_COMMAND_ACK"), short_message("RCC_COMMAN"),
               short_message("RCC_WRENCH_SRR"), short_message("RCC_HEARTBEAT_SUPERVISOR", ""),
               short_message("RCC_HEARTBEAT_EXECUTIVE")});
  EXPECT_EQ(got, (std::vector<std::string>{short_message("RCC_COMMAND"),
                                           short_message("RCC_HEARTBEAT_SUPERVISOR", "")}));
}

TEST_F(LoopbackPair, FragmentsForeignPacketsAndRuntsPassForTheReceiverToCount) {
  ASSERT_TRUE(attach_filter(receiver_, lcm_channel_filter({"RCC_COMMAND"})));
  const std::string runt("LC02\0\0\0\1A", 9);  // no room for a name and its NUL
  const std::vector<std::string> sent{fragment(0), fragment(1), "random junk", runt, "LC0"};
  EXPECT_EQ(through(sent), sent);
}

TEST_F(LoopbackPair, ANewFilterReplacesTheLastAndDetachingPassesEverything) {
  ASSERT_TRUE(attach_filter(receiver_, lcm_channel_filter({"A"})));
  ASSERT_TRUE(attach_filter(receiver_, lcm_channel_filter({"B"})));
  EXPECT_EQ(through({short_message("A"), short_message("B")}), (std::vector<std::string>{short_message("B")}));
  ASSERT_TRUE(attach_filter(receiver_, lcm_channel_filter({})));
  EXPECT_TRUE(through({short_message("A"), short_message("B")}).empty());
  ASSERT_TRUE(detach_filter(receiver_));
  EXPECT_EQ(through({short_message("A")}), (std::vector<std::string>{short_message("A")}));
}

TEST_F(LoopbackPair, NamesOfEveryLengthUpToLcmsLimitAreComparedWhole) {
  std::vector<std::string> names;
  for (std::size_t n = 1; n <= 63; ++n) names.push_back(std::string(n, 'x'));
  ASSERT_TRUE(attach_filter(receiver_, lcm_channel_filter({names[0], names[5], names[62]})));
  std::vector<std::string> sent;
  for (const std::string& name : names) sent.push_back(short_message(name, ""));
  EXPECT_EQ(through(sent), (std::vector<std::string>{sent[0], sent[5], sent[62]}));
}

TEST(ChannelFilter, NamesLcmCannotCarryAreRefusedByName) {
  EXPECT_THROW(lcm_channel_filter({""}), std::invalid_argument);
  EXPECT_THROW(lcm_channel_filter({std::string(64, 'x')}), std::invalid_argument);
  try {
    lcm_channel_filter({"OK", std::string("BAD\0NAME", 8)});
    FAIL() << "a name with a NUL was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1 to 63 bytes without a NUL"), std::string::npos);
  }
}

}  // namespace
}  // namespace rcc::gate
