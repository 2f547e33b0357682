// libFuzzer target: whatever arrives on RCC_COMMAND or RCC_HEARTBEAT_SUPERVISOR goes through the
// executive's decode-and-admission path (executive_node.cc on_command / on_supervisor_heartbeat,
// without the LCM socket and the world): decode of the whole buffer, the HMAC check, and for a
// command the content check, session and seq admission (against a tracker that owns a session)
// and the seq-gap accounting. Contract checked: no crash, no sanitizer report, no exception
// escapes, every verdict that rejects names a reason, a rejected command changes no tracker state.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "rcc/command_t.hpp"
#include "rcc/heartbeat_t.hpp"
#include "rcc/executive/command_check.h"
#include "rcc/executive/message_auth.h"
#include "rcc/executive/safe_decode.h"
#include "rcc/executive/seq_gaps.h"

using namespace rcc::executive;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const MacKey key = [] {
    MacKey k{};
    for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<uint8_t>(i * 7 + 1);
    return k;
  }();
  static SeqGaps gaps;
  const int length = static_cast<int>(size > 1u << 20 ? 1u << 20 : size);

  rcc::command_t command;
  if (decode_whole(command, data, static_cast<uint32_t>(length))) {
    (void)verify_trailing_mac(key, data, size);
    (void)trailing_mac_is_zero(data, size);
    SessionTracker sessions(2.0);
    rcc::command_t owner{};
    owner.session_id = 42;
    owner.seq = 100;
    owner.kind = rcc::command_t::KIND_DRIVE;
    sessions.record_accepted(owner, 0.0);
    for (const bool busy : {false, true}) {
      const CommandVerdict verdict = admit(command, sessions, busy, 1.0);
      if (!verdict.accepted && verdict.reason.empty()) std::abort();
      if (sessions.owner() != 42 || sessions.last_seq() != 100) std::abort();  // check changes nothing
      if (verdict.accepted && command.kind != rcc::command_t::KIND_PING &&
          !is_foreign_stop(command, sessions)) {
        SessionTracker copy = sessions;
        copy.record_accepted(command, 1.0);
      }
    }
    (void)kind_name(command.kind);
    gaps.observe(command.session_id % 8, command.seq % 8192);  // bounded per-input cost
    (void)gaps.open();
  }
  rcc::heartbeat_t heartbeat;
  if (decode_whole(heartbeat, data, static_cast<uint32_t>(length))) {
    (void)verify_trailing_mac(key, data, size);
  }
  return 0;
}
