// The executive's session keys on its I/O thread: which key a session's messages carry, the
// answer to a KIND_HELLO, and why a mac failed (see executive_node.h, "session keys", and
// session_keys.h for the derivation).
//
// Contract:
//   - key_for(session): the session's key once its hello was answered, else the long-term key;
//     nullptr without a key (--insecure-no-auth: nothing is signed or checked).
//   - answer_hello: an authentic, in-window hello passes admission (check_content: a non-zero
//     session and nonce), then SessionKeys::open: the first hello of a session derives its key
//     with a new executive nonce, the same hello again gets the same nonce, a hello with another
//     nonce for a session that has a key is refused (REASON_WRONG_SESSION). The ack carries the
//     executive's nonce (zeros when refused) and is signed with the long-term key. Without a key
//     the hello is answered with a random nonce and no key is kept.
//   - mac_failure counts the failure (auth_rejected; long_term_key_rejected when the bytes carry
//     the long-term key's mac for a session that has a session key) and says which it was.
#include <string>

#include "rcc/command_ack_t.hpp"
#include "rcc/executive/executive_node.h"

namespace rcc::executive {

const MacKey* ExecutiveNode::key_for(int64_t session_id) const {
  if (!options_.key) return nullptr;
  const SessionKey* entry = session_id != 0 ? session_keys_.find(session_id) : nullptr;
  return entry != nullptr ? &entry->key : &*options_.key;
}

bool ExecutiveNode::authentic(const lcm::ReceiveBuffer& buffer, const MacKey* key) const {
  if (key == nullptr) return true;
  return verify_trailing_mac(*key, static_cast<const uint8_t*>(buffer.data), buffer.data_size);
}

void ExecutiveNode::answer_hello(const rcc::command_t& command) {
  CommandVerdict verdict = admit(command, admission_state(steady_now_s(), /*authenticated=*/true));
  Nonce executive_nonce{};
  if (verdict.accepted && !options_.key) {
    executive_nonce = random_nonce();
  } else if (verdict.accepted) {
    const Nonce supervisor_nonce = nonce_from_halves(command.session_nonce_high, command.session_nonce_low);
    const SessionKey* entry =
        session_keys_.open(*options_.key, command.session_id, supervisor_nonce, sessions_.owner());
    if (entry != nullptr) {
      executive_nonce = entry->executive_nonce;
    } else {
      verdict = CommandVerdict::reject(
          rcc::command_ack_t::REASON_WRONG_SESSION,
          "hello of session " + std::to_string(command.session_id) +
              " with another nonce: the session already has a key, and a key is never "
              "replaced; accepted: the same hello again, or a new session_id");
    }
  }
  ++(verdict.accepted ? counters_.accepted : counters_.rejected);
  publish_ack(command, verdict, executive_nonce);
}

std::string ExecutiveNode::mac_failure(const lcm::ReceiveBuffer& buffer, int64_t session_id) {
  ++counters_.auth_rejected;
  const auto* data = static_cast<const uint8_t*>(buffer.data);
  if (trailing_mac_is_zero(data, buffer.data_size)) {
    return "mac is missing (all zero); accepted: HMAC-SHA256 with this executive's key (rcc keygen)";
  }
  if (session_id == 0) return "mac is wrong: not the long-term key's (rcc keygen)";
  if (session_keys_.find(session_id) == nullptr) {
    return "mac is wrong: not the long-term key's (rcc keygen), and session " +
           std::to_string(session_id) +
           " has no session key here (no hello of it was answered by this executive)";
  }
  if (verify_trailing_mac(*options_.key, data, buffer.data_size)) {
    ++counters_.long_term_key_rejected;
    return "signed with the long-term key, but session " + std::to_string(session_id) +
           " has a session key (its hello was answered); accepted: the session key";
  }
  return "mac is wrong: not session " + std::to_string(session_id) +
         "'s session key (another session's key, or no key)";
}

}  // namespace rcc::executive
