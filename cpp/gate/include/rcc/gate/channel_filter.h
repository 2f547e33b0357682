// A kernel socket filter (classic BPF, SO_ATTACH_FILTER) that keeps the short LCM messages of
// channels a receiver does not read out of its socket, so that the kernel never queues, copies
// or wakes the receiver for them.
//
// Contract (LCM's UDP multicast framing, udpm_receiver.h; on a UDP socket the filter sees the UDP
// header, 8 bytes, before the datagram):
//   - lcm_channel_filter(channels) is a program under which a datagram
//       passes when it is a short message ("LC02") on one of `channels` (its name and NUL at
//         bytes 8 on, exactly: "RCC_COMMAND" is not "RCC_COMMAND_ACK");
//       passes when it is anything else a receiver counts: a fragment ("LC03": only fragment 0
//         names its channel), a datagram that is not LCM's, and one too short (under 10 bytes)
//         to hold the short header, a one-byte name and its NUL;
//       is dropped when it is a short message on any other channel (including a name with no NUL
//         in reach: a receiver's own check would read it as a channel it does not want, or not
//         LCM's).
//     std::invalid_argument for an empty name, one over 63 bytes or with a NUL in it.
//   - attach_filter(fd, program) attaches it to socket `fd` (replacing the socket's filter, at
//     once for every datagram after); detach_filter(fd) removes it. Both false (errno set) when
//     the kernel refuses.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rcc::gate {

/// One classic BPF instruction (the layout of Linux's struct sock_filter).
struct FilterInstruction {
  uint16_t code;
  uint8_t jump_true;
  uint8_t jump_false;
  uint32_t k;
};

std::vector<FilterInstruction> lcm_channel_filter(const std::vector<std::string>& channels);

bool attach_filter(int fd, const std::vector<FilterInstruction>& program);
bool detach_filter(int fd);

}  // namespace rcc::gate
