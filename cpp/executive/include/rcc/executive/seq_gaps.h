// Loss made visible: gaps in each session's command sequence numbers.
//
// Contract (I/O thread only; pure logic, no allocation beyond the bounded sets):
//   - observe(session, seq) for every authentic, in-window command (PING included: the
//     supervisor numbers every command). A seq above the session's highest so far opens a gap of
//     every seq skipped (counted in gaps()); a seq that fills an open gap closes it (recovered(),
//     the supervisor's re-send arrived). open() = gaps() − recovered() − forgotten.
//   - A session's first command opens the gap 1 .. seq−1 (its earlier commands were lost).
//   - Bounded: at most kMaxOpenPerSession open seqs are remembered per session (a larger jump is
//     counted in gaps() and in unrecoverable(), and cannot be closed); at most kMaxSessions
//     sessions are tracked (the least recently seen one is forgotten, its open gaps with it,
//     counted in unrecoverable()).
#pragma once

#include <cstddef>
#include <cstdint>
#include <list>
#include <set>

namespace rcc::executive {

class SeqGaps {
 public:
  static constexpr std::size_t kMaxOpenPerSession = 16384;
  static constexpr std::size_t kMaxSessions = 16;

  void observe(int64_t session_id, int64_t seq);

  int64_t gaps() const { return gaps_; }
  int64_t recovered() const { return recovered_; }
  int64_t unrecoverable() const { return unrecoverable_; }
  /// Seqs skipped and not (yet) received, over the tracked sessions.
  int64_t open() const;

 private:
  struct Session {
    int64_t id = 0;
    int64_t highest = 0;
    std::set<int64_t> missing;
  };
  Session& find(int64_t session_id);

  std::list<Session> sessions_;  // most recently seen first
  int64_t gaps_ = 0;
  int64_t recovered_ = 0;
  int64_t unrecoverable_ = 0;
};

/// Datagrams the kernel dropped on this process's UDP sockets because their receive buffer was
/// full (the "drops" column of /proc/net/udp and udp6 for the sockets among /proc/self/fd); -1
/// when it cannot be read. Linux only; reads /proc (not for the control thread).
int64_t udp_receive_drops();

}  // namespace rcc::executive
