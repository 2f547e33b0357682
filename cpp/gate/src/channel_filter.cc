// The LCM channel filter's program (see channel_filter.h): one block per wanted channel, each
// comparing the datagram's name bytes with the channel's, its NUL included, four bytes at a time.
#include "rcc/gate/channel_filter.h"

#include <linux/filter.h>
#include <sys/socket.h>

#include <stdexcept>

namespace rcc::gate {
namespace {

constexpr uint32_t kUdpHeader = 8;
constexpr uint32_t kShortMessageMagic = 0x4c433032;  // "LC02"
constexpr uint32_t kChannelAt = kUdpHeader + 8;
constexpr uint32_t kShortestMessage = kChannelAt + 2;  // a one-byte name and its NUL
constexpr std::size_t kLongestChannel = 63;
constexpr uint32_t kPass = 0xFFFFFFFFu;  // the whole datagram
constexpr uint32_t kDrop = 0;

FilterInstruction statement(uint16_t code, uint32_t k) { return FilterInstruction{code, 0, 0, k}; }

FilterInstruction jump(uint16_t code, uint32_t k, uint8_t jump_true, uint8_t jump_false) {
  return FilterInstruction{code, jump_true, jump_false, k};
}

void check_name(const std::string& channel) {
  if (channel.empty() || channel.size() > kLongestChannel || channel.find('\0') != std::string::npos) {
    throw std::invalid_argument("an LCM channel filter needs names of 1 to 63 bytes without a NUL, not \"" +
                                channel + "\"");
  }
}

// The name's bytes and NUL as loads of 4, 2 and 1 bytes: (size code, offset, big-endian value).
struct Load {
  uint16_t size;
  uint32_t offset;
  uint32_t value;
};

std::vector<Load> loads_of(const std::string& channel) {
  std::string bytes = channel;
  bytes.push_back('\0');
  std::vector<Load> loads;
  std::size_t at = 0;
  while (at < bytes.size()) {
    const std::size_t left = bytes.size() - at;
    const std::size_t width = left >= 4 ? 4 : left >= 2 ? 2 : 1;
    uint32_t value = 0;
    for (std::size_t i = 0; i < width; ++i) value = (value << 8) | static_cast<uint8_t>(bytes[at + i]);
    const uint16_t size = width == 4 ? BPF_W : width == 2 ? BPF_H : BPF_B;
    loads.push_back(Load{size, kChannelAt + static_cast<uint32_t>(at), value});
    at += width;
  }
  return loads;
}

// Passes the datagram when its name is `channel`, else falls through to the next block.
void append_block(std::vector<FilterInstruction>& program, const std::string& channel) {
  const std::vector<Load> loads = loads_of(channel);
  const auto block_rest = static_cast<uint8_t>(2 * loads.size() + 1);  // the loads and the pass
  program.push_back(statement(BPF_LD | BPF_W | BPF_LEN, 0));
  program.push_back(jump(BPF_JMP | BPF_JGE | BPF_K, kChannelAt + static_cast<uint32_t>(channel.size()) + 1, 0,
                         block_rest));
  for (std::size_t i = 0; i < loads.size(); ++i) {
    const auto skip = static_cast<uint8_t>(2 * (loads.size() - i - 1) + 1);
    program.push_back(statement(static_cast<uint16_t>(BPF_LD | loads[i].size | BPF_ABS), loads[i].offset));
    program.push_back(jump(BPF_JMP | BPF_JEQ | BPF_K, loads[i].value, 0, skip));
  }
  program.push_back(statement(BPF_RET | BPF_K, kPass));
}

}  // namespace

std::vector<FilterInstruction> lcm_channel_filter(const std::vector<std::string>& channels) {
  for (const std::string& channel : channels) check_name(channel);
  std::vector<FilterInstruction> program;
  program.push_back(statement(BPF_LD | BPF_W | BPF_LEN, 0));
  program.push_back(jump(BPF_JMP | BPF_JGE | BPF_K, kShortestMessage, 1, 0));
  program.push_back(statement(BPF_RET | BPF_K, kPass));  // too short to be a short message
  program.push_back(statement(BPF_LD | BPF_W | BPF_ABS, kUdpHeader));
  program.push_back(jump(BPF_JMP | BPF_JEQ | BPF_K, kShortMessageMagic, 1, 0));
  program.push_back(statement(BPF_RET | BPF_K, kPass));  // a fragment, or not LCM's
  for (const std::string& channel : channels) append_block(program, channel);
  program.push_back(statement(BPF_RET | BPF_K, kDrop));
  return program;
}

bool attach_filter(int fd, const std::vector<FilterInstruction>& program) {
  static_assert(sizeof(FilterInstruction) == sizeof(sock_filter), "the layout of struct sock_filter");
  std::vector<sock_filter> code(program.size());
  for (std::size_t i = 0; i < program.size(); ++i) {
    code[i] = sock_filter{program[i].code, program[i].jump_true, program[i].jump_false, program[i].k};
  }
  sock_fprog fprog{static_cast<unsigned short>(code.size()), code.data()};
  return ::setsockopt(fd, SOL_SOCKET, SO_ATTACH_FILTER, &fprog, sizeof fprog) == 0;
}

bool detach_filter(int fd) {
  int unused = 0;
  return ::setsockopt(fd, SOL_SOCKET, SO_DETACH_FILTER, &unused, sizeof unused) == 0;
}

}  // namespace rcc::gate
