// A UDP multicast receiver of LCM's wire protocol (the supervisor's gate and the executive): many
// packets per system call.
// LCM's own udpm receiver hands each packet from its thread to the caller through a pipe, about
// five system calls per message; under a junk flood that is most of a junk packet's cost.
//
// Contract (LCM's UDP multicast protocol: a short message is one packet, "LC02", a sequence
// number, the channel and its NUL, the payload; a longer one is fragments, "LC03", a sequence
// number, the message size, the fragment's offset, number and count, the channel and its NUL in
// fragment 0 only, then the data; all big-endian):
//   - UdpmReceiver(url): joins the group of a udpm:// URL on a socket of its own bound to the
//     group's port (SO_REUSEADDR: other receivers share it), with the URL's recv_buf_size;
//     std::runtime_error when it cannot.
//   - readable(timeout_ms): 1 once a packet waits, 0 after timeout_ms, -1 on a socket error.
//   - read(sink): reads what is queued without waiting (recvmmsg, at most kBatch packets) and
//     hands sink.message(channel, data, size) every complete message on a channel
//     sink.wants(channel): a short one at once, a fragmented one when its last fragment has
//     come. Returns the packets read, or -1 on a socket error.
//   - A packet that is not LCM's (too short, another magic, no NUL within 64 bytes of channel,
//     a fragment outside its message) is counted in not_lcm(). A message of a wanted channel
//     left incomplete when kMaxPartial messages are being reassembled (the oldest goes) or
//     larger than kMaxMessageBytes goes to sink.incomplete(channel). LcmReassembler does the
//     framing alone (no socket), packet by packet.
//   - accept_only(channels): the socket takes, of the short messages, only those on `channels`
//     (a kernel filter, channel_filter.h: the rest never reach it, so they cost it no read and no
//     wake-up; fragments and packets that are not LCM's still do); accept_all() lifts it. Both
//     false (errno set) when the kernel refuses, the socket then taking what it took before.
//     From the first filter on, kernel_dropped() is unknown (the kernel counts the filter's
//     drops with a full buffer's).
//   - Not thread-safe: one caller at a time (lcm_gate.h serializes them).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

struct msghdr;  // <sys/socket.h>

namespace rcc::gate {

// LCM's framing, packet by packet: complete messages out (see the contract above).
class LcmReassembler {
 public:
  static constexpr std::size_t kMaxPartial = 64;
  static constexpr uint32_t kMaxMessageBytes = 64u << 20;

  struct Sink {
    virtual ~Sink() = default;
    virtual bool wants(const std::string& channel) = 0;
    virtual void message(const std::string& channel, const uint8_t* data, std::size_t size) = 0;
    virtual void incomplete(const std::string& channel) = 0;
  };

  /// One packet from `sender` (any number naming the sender's address and port).
  void feed(const uint8_t* bytes, std::size_t size, uint64_t sender, Sink& sink);
  uint64_t not_lcm() const { return not_lcm_; }

 private:
  struct Partial {
    std::string channel;
    std::vector<uint8_t> data;
    std::vector<bool> got;
    uint32_t missing = 0;
  };
  using PartialKey = std::pair<uint64_t, uint32_t>;  // sender, sequence number

  void fragment(const uint8_t* bytes, std::size_t size, uint64_t sender, Sink& sink);
  Partial* start_partial(const PartialKey& key, const std::string& channel, uint32_t size, uint16_t count,
                         Sink& sink);
  void finish(const PartialKey& key, Sink& sink);

  uint64_t not_lcm_ = 0;
  std::map<PartialKey, Partial> partial_;
  std::deque<PartialKey> order_;  // oldest first
};

class UdpmReceiver {
 public:
  static constexpr int kBatch = 64;
  using Sink = LcmReassembler::Sink;

  explicit UdpmReceiver(const std::string& url);
  ~UdpmReceiver();
  UdpmReceiver(const UdpmReceiver&) = delete;
  UdpmReceiver& operator=(const UdpmReceiver&) = delete;

  int readable(int timeout_ms);
  /// The socket, for a caller that polls it beside other descriptors (then calls read).
  int fd() const { return fd_; }
  int read(Sink& sink);
  bool accept_only(const std::vector<std::string>& channels);
  bool accept_all();
  /// A channel filter has been attached (kernel_dropped() is unknown from then on).
  bool ever_filtered() const { return ever_filtered_; }
  uint64_t not_lcm() const { return reassembler_.not_lcm(); }
  /// Packets the kernel dropped because this socket's buffer was full, as far as the packets
  /// read since tell (SO_RXQ_OVFL: each datagram carries the running count); none (unknown)
  /// once a channel filter has been attached: the kernel counts its drops in the same count.
  std::optional<uint64_t> kernel_dropped() const {
    return ever_filtered_ ? std::nullopt : std::optional<uint64_t>(kernel_dropped_);
  }

 private:
  void note_kernel_drops(const msghdr& header);

  int fd_ = -1;
  uint64_t kernel_dropped_ = 0;
  uint32_t last_overflow_count_ = 0;
  bool ever_filtered_ = false;
  std::vector<uint8_t> buffers_;
  LcmReassembler reassembler_;
};

}  // namespace rcc::gate
