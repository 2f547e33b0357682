// Per-session keys (see session_keys.h).
#include "rcc/executive/session_keys.h"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>

#include <openssl/evp.h>
#include <openssl/kdf.h>
#include <openssl/rand.h>

namespace rcc::executive {
namespace {

constexpr char kInfoLabel[] = "rcc session key v1";

struct ContextFree {
  void operator()(EVP_PKEY_CTX* context) const { EVP_PKEY_CTX_free(context); }
};

}  // namespace

std::vector<uint8_t> hkdf_sha256(const std::vector<uint8_t>& salt, const std::vector<uint8_t>& ikm,
                                 const std::vector<uint8_t>& info, std::size_t length) {
  if (length == 0 || length > 255 * 32) {
    throw std::invalid_argument("HKDF-SHA256 length " + std::to_string(length) +
                                " bytes; accepted: 1 to 8160");
  }
  std::unique_ptr<EVP_PKEY_CTX, ContextFree> context(EVP_PKEY_CTX_new_id(EVP_PKEY_HKDF, nullptr));
  const std::vector<uint8_t> zero_salt(32, 0);
  const std::vector<uint8_t>& used_salt = salt.empty() ? zero_salt : salt;
  std::vector<uint8_t> out(length);
  std::size_t out_length = length;
  if (!context || EVP_PKEY_derive_init(context.get()) <= 0 ||
      EVP_PKEY_CTX_set_hkdf_md(context.get(), EVP_sha256()) <= 0 ||
      EVP_PKEY_CTX_set1_hkdf_salt(context.get(), used_salt.data(), static_cast<int>(used_salt.size())) <= 0 ||
      EVP_PKEY_CTX_set1_hkdf_key(context.get(), ikm.data(), static_cast<int>(ikm.size())) <= 0 ||
      EVP_PKEY_CTX_add1_hkdf_info(context.get(), info.data(), static_cast<int>(info.size())) <= 0 ||
      EVP_PKEY_derive(context.get(), out.data(), &out_length) <= 0 || out_length != length) {
    throw std::runtime_error("HKDF-SHA256 failed (OpenSSL)");
  }
  return out;
}

MacKey derive_session_key(const MacKey& long_term, int64_t session_id, const Nonce& supervisor_nonce,
                          const Nonce& executive_nonce) {
  std::vector<uint8_t> salt(supervisor_nonce.begin(), supervisor_nonce.end());
  salt.insert(salt.end(), executive_nonce.begin(), executive_nonce.end());
  std::vector<uint8_t> info(kInfoLabel, kInfoLabel + sizeof kInfoLabel - 1);
  const auto id = static_cast<uint64_t>(session_id);
  for (int shift = 56; shift >= 0; shift -= 8) info.push_back(static_cast<uint8_t>(id >> shift));
  const std::vector<uint8_t> bytes =
      hkdf_sha256(salt, std::vector<uint8_t>(long_term.begin(), long_term.end()), info, 32);
  MacKey key{};
  std::copy(bytes.begin(), bytes.end(), key.begin());
  return key;
}

Nonce random_nonce() {
  Nonce nonce{};
  if (RAND_bytes(nonce.data(), static_cast<int>(nonce.size())) != 1) {
    throw std::runtime_error("no random bytes for a session nonce (OpenSSL RAND_bytes)");
  }
  return nonce;
}

Nonce nonce_from_halves(int64_t high, int64_t low) {
  Nonce nonce{};
  for (int i = 0; i < 8; ++i) {
    nonce[static_cast<std::size_t>(i)] = static_cast<uint8_t>(static_cast<uint64_t>(high) >> (56 - 8 * i));
    nonce[static_cast<std::size_t>(8 + i)] = static_cast<uint8_t>(static_cast<uint64_t>(low) >> (56 - 8 * i));
  }
  return nonce;
}

void nonce_to_halves(const Nonce& nonce, int64_t& high, int64_t& low) {
  uint64_t h = 0, l = 0;
  for (std::size_t i = 0; i < 8; ++i) {
    h = (h << 8) | nonce[i];
    l = (l << 8) | nonce[8 + i];
  }
  high = static_cast<int64_t>(h);
  low = static_cast<int64_t>(l);
}

const SessionKey* SessionKeys::open(const MacKey& long_term, int64_t session_id,
                                    const Nonce& supervisor_nonce, int64_t keep) {
  if (const auto found = keys_.find(session_id); found != keys_.end()) {
    return found->second.supervisor_nonce == supervisor_nonce ? &found->second : nullptr;
  }
  make_room(keep);
  SessionKey entry;
  entry.supervisor_nonce = supervisor_nonce;
  entry.executive_nonce = random_nonce();
  entry.key = derive_session_key(long_term, session_id, supervisor_nonce, entry.executive_nonce);
  order_.push_back(session_id);
  return &(keys_[session_id] = entry);
}

const SessionKey* SessionKeys::find(int64_t session_id) const {
  const auto found = keys_.find(session_id);
  return found == keys_.end() ? nullptr : &found->second;
}

void SessionKeys::make_room(int64_t keep) {
  while (keys_.size() >= kMaxSessions) {
    const auto oldest = std::find_if(order_.begin(), order_.end(), [keep](int64_t id) { return id != keep; });
    keys_.erase(*oldest);
    order_.erase(oldest);
  }
}

}  // namespace rcc::executive
