// The supervisor's UDP multicast receiver of LCM's wire protocol (see udpm_receiver.h).
#include "rcc/gate/udpm_receiver.h"

#include "rcc/gate/channel_filter.h"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace rcc::gate {
namespace {

constexpr uint32_t kMagicShort = 0x4c433032;  // "LC02"
constexpr uint32_t kMagicLong = 0x4c433033;   // "LC03"
constexpr std::size_t kShortHeader = 8;
constexpr std::size_t kLongHeader = 20;
constexpr std::size_t kMaxChannel = 63;
constexpr std::size_t kPacketBytes = 65536;

uint32_t be32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | p[3];
}

uint16_t be16(const uint8_t* p) { return static_cast<uint16_t>((p[0] << 8) | p[1]); }

// The channel name at `p` (at most `size` bytes, NUL-terminated within kMaxChannel + 1), or false.
bool channel_at(const uint8_t* p, std::size_t size, std::string& channel) {
  const std::size_t limit = std::min(size, kMaxChannel + 1);
  const auto* end = static_cast<const uint8_t*>(std::memchr(p, 0, limit));
  if (end == nullptr) return false;
  channel.assign(reinterpret_cast<const char*>(p), static_cast<std::size_t>(end - p));
  return true;
}

struct Group {
  in_addr address{};
  uint16_t port = 7667;
  int recv_buf_size = 0;
};

Group parse_url(const std::string& url) {
  const std::string scheme = "udpm://";
  if (url.rfind(scheme, 0) != 0) throw std::runtime_error("not a udpm URL: " + url);
  const std::string rest = url.substr(scheme.size());
  const std::string where = rest.substr(0, rest.find('?'));
  Group group;
  const std::string host = where.empty() ? "239.255.76.67" : where.substr(0, where.find(':'));
  if (inet_aton(host.c_str(), &group.address) == 0) throw std::runtime_error("bad multicast address in " + url);
  if (where.find(':') != std::string::npos) group.port = static_cast<uint16_t>(std::stoi(where.substr(where.find(':') + 1)));
  const std::size_t query = rest.find('?');
  const std::string key = "recv_buf_size=";
  const std::size_t at = query == std::string::npos ? std::string::npos : rest.find(key, query);
  if (at != std::string::npos) group.recv_buf_size = std::stoi(rest.substr(at + key.size()));
  return group;
}

int open_socket(const Group& group) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return -1;
  const int on = 1;
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr = group.address;
  address.sin_port = htons(group.port);
  ip_mreq membership{};
  membership.imr_multiaddr = group.address;
  membership.imr_interface.s_addr = htonl(INADDR_ANY);
  const bool ok =
      ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on) == 0 &&
      (group.recv_buf_size <= 0 ||
       ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &group.recv_buf_size, sizeof group.recv_buf_size) == 0) &&
      ::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0 &&
      ::setsockopt(fd, IPPROTO_IP, IP_ADD_MEMBERSHIP, &membership, sizeof membership) == 0;
  if (!ok) {
    ::close(fd);
    return -1;
  }
  // Best effort: with it, each datagram carries the socket's count of packets the kernel
  // dropped for a full buffer (kernel_dropped()); without it that count stays 0.
  ::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);
  return fd;
}

}  // namespace

UdpmReceiver::UdpmReceiver(const std::string& url) : buffers_(kBatch * kPacketBytes) {
  fd_ = open_socket(parse_url(url));
  if (fd_ < 0) throw std::runtime_error("cannot join the LCM group of " + url + ": " + std::strerror(errno));
}

UdpmReceiver::~UdpmReceiver() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpmReceiver::accept_only(const std::vector<std::string>& channels) {
  const bool attached = attach_filter(fd_, lcm_channel_filter(channels));
  ever_filtered_ = ever_filtered_ || attached;
  return attached;
}

bool UdpmReceiver::accept_all() { return detach_filter(fd_); }

int UdpmReceiver::readable(int timeout_ms) {
  pollfd ready{fd_, POLLIN, 0};
  const int polled = ::poll(&ready, 1, std::max(0, timeout_ms));
  if (polled < 0) return errno == EINTR ? 0 : -1;
  return polled;
}

void UdpmReceiver::note_kernel_drops(const msghdr& header) {
  for (cmsghdr* c = CMSG_FIRSTHDR(const_cast<msghdr*>(&header)); c != nullptr;
       c = CMSG_NXTHDR(const_cast<msghdr*>(&header), c)) {
    if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SO_RXQ_OVFL) continue;
    uint32_t dropped = 0;  // the socket's running count, wrapping at 2^32
    std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
    kernel_dropped_ += static_cast<uint32_t>(dropped - last_overflow_count_);
    last_overflow_count_ = dropped;
  }
}

int UdpmReceiver::read(Sink& sink) {
  constexpr std::size_t kControlBytes = CMSG_SPACE(sizeof(uint32_t));
  mmsghdr messages[kBatch];
  iovec vectors[kBatch];
  sockaddr_in senders[kBatch];
  alignas(cmsghdr) unsigned char control[kBatch][kControlBytes];
  std::memset(messages, 0, sizeof messages);
  for (int i = 0; i < kBatch; ++i) {
    vectors[i] = iovec{buffers_.data() + i * kPacketBytes, kPacketBytes};
    messages[i].msg_hdr.msg_iov = &vectors[i];
    messages[i].msg_hdr.msg_iovlen = 1;
    messages[i].msg_hdr.msg_name = &senders[i];
    messages[i].msg_hdr.msg_namelen = sizeof senders[i];
    messages[i].msg_hdr.msg_control = control[i];
    messages[i].msg_hdr.msg_controllen = kControlBytes;
  }
  const int got = ::recvmmsg(fd_, messages, kBatch, MSG_DONTWAIT, nullptr);
  if (got < 0) return errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR ? 0 : -1;
  for (int i = 0; i < got; ++i) {
    note_kernel_drops(messages[i].msg_hdr);
    const uint64_t sender = (uint64_t{senders[i].sin_addr.s_addr} << 16) | senders[i].sin_port;
    reassembler_.feed(buffers_.data() + i * kPacketBytes, messages[i].msg_len, sender, sink);
  }
  return got;
}

void LcmReassembler::feed(const uint8_t* bytes, std::size_t size, uint64_t sender, Sink& sink) {
  if (size >= kShortHeader && be32(bytes) == kMagicShort) {
    std::string channel;
    if (!channel_at(bytes + kShortHeader, size - kShortHeader, channel)) {
      ++not_lcm_;
      return;
    }
    const std::size_t start = kShortHeader + channel.size() + 1;
    if (sink.wants(channel)) sink.message(channel, bytes + start, size - start);
    return;
  }
  if (size >= kLongHeader && be32(bytes) == kMagicLong) {
    fragment(bytes, size, sender, sink);
    return;
  }
  ++not_lcm_;
}

void LcmReassembler::fragment(const uint8_t* bytes, std::size_t size, uint64_t sender, Sink& sink) {
  const PartialKey key{sender, be32(bytes + 4)};
  const uint32_t message_size = be32(bytes + 8);
  const uint32_t offset = be32(bytes + 12);
  const uint16_t number = be16(bytes + 16);
  const uint16_t count = be16(bytes + 18);
  std::size_t start = kLongHeader;
  std::string channel;
  if (number == 0) {
    if (!channel_at(bytes + start, size - start, channel)) {
      ++not_lcm_;
      return;
    }
    start += channel.size() + 1;
  }
  const std::size_t length = size - start;
  if (number >= count || uint64_t{offset} + length > message_size) {
    ++not_lcm_;
    return;
  }
  auto found = partial_.find(key);
  Partial* partial = found == partial_.end() ? nullptr : &found->second;
  if (partial == nullptr && number == 0) partial = start_partial(key, channel, message_size, count, sink);
  if (partial == nullptr) return;  // another channel's, or its fragment 0 never came
  if (partial->data.size() != message_size || partial->got.size() != count) {
    ++not_lcm_;  // a fragment that does not belong to the message of its sequence number
    return;
  }
  if (!partial->got[number]) {
    std::memcpy(partial->data.data() + offset, bytes + start, length);
    partial->got[number] = true;
    --partial->missing;
  }
  if (partial->missing == 0) finish(key, sink);
}

void LcmReassembler::finish(const PartialKey& key, Sink& sink) {
  const Partial& partial = partial_[key];
  sink.message(partial.channel, partial.data.data(), partial.data.size());
  order_.erase(std::find(order_.begin(), order_.end(), key));
  partial_.erase(key);
}

LcmReassembler::Partial* LcmReassembler::start_partial(const PartialKey& key, const std::string& channel,
                                                   uint32_t size, uint16_t count, Sink& sink) {
  if (!sink.wants(channel)) return nullptr;
  if (size > kMaxMessageBytes || count == 0) {
    sink.incomplete(channel);
    return nullptr;
  }
  if (partial_.size() >= kMaxPartial) {
    const PartialKey oldest = order_.front();
    order_.pop_front();
    sink.incomplete(partial_[oldest].channel);
    partial_.erase(oldest);
  }
  Partial& partial = partial_[key];
  partial.channel = channel;
  partial.data.resize(size);
  partial.got.assign(count, false);
  partial.missing = count;
  order_.push_back(key);
  return &partial;
}

}  // namespace rcc::gate
