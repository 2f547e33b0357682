// The supervisor's checks of a message from the executive (see packet_gate.h).
#include "rcc/gate/packet_gate.h"

#include <algorithm>
#include <cstring>

namespace rcc::gate {
namespace {

bool anonymous_answer(const uint8_t* data) {
  const uint8_t* id = data + kSessionIdOffset;
  return std::all_of(id, id + 8, [](uint8_t b) { return b == 0; });
}

bool signed_by(const std::optional<executive::MacKey>& key, const uint8_t* data, std::size_t size) {
  return key.has_value() && executive::verify_trailing_mac(*key, data, size);
}

}  // namespace

Verdict check(const Rule& rule, const Keys& keys, const uint8_t* data, std::size_t size) noexcept {
  if (!rule.fingerprint) return Verdict::kPass;
  if (data == nullptr || size <= kSignedTailBytes ||
      std::memcmp(data, rule.fingerprint->data(), kFingerprintBytes) != 0) {
    return Verdict::kMalformed;
  }
  if (!keys.long_term) return Verdict::kPass;
  const bool needs_session_key =
      keys.session && rule.session && !(rule.anonymous && anonymous_answer(data));
  if (!needs_session_key) return signed_by(keys.long_term, data, size) ? Verdict::kPass : Verdict::kForged;
  if (signed_by(keys.session, data, size)) return Verdict::kPass;
  return signed_by(keys.long_term, data, size) ? Verdict::kLongTermKey : Verdict::kForged;
}

const char* reason(Verdict verdict) noexcept {
  switch (verdict) {
    case Verdict::kPass: return "pass";
    case Verdict::kMalformed: return "malformed";
    case Verdict::kForged: return "forged";
    case Verdict::kLongTermKey: return "long_term_key";
  }
  return "unknown";
}

}  // namespace rcc::gate
