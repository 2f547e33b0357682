// Message authentication (see message_auth.h).
#include "rcc/executive/message_auth.h"

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <sys/stat.h>
#include <unistd.h>

namespace rcc::executive {
namespace {

std::string parent_directory(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

std::string default_key_path() {
  if (const char* explicit_path = std::getenv("RCC_KEY_FILE"); explicit_path && *explicit_path) {
    return explicit_path;
  }
  if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg && *xdg) {
    return std::string(xdg) + "/rcc/rcc.key";
  }
  const char* home = std::getenv("HOME");
  return std::string(home && *home ? home : ".") + "/.config/rcc/rcc.key";
}

MacKey load_key(const std::string& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    throw std::runtime_error("no key file at " + path +
                             ": create one with `rcc keygen` (or pass --key-file FILE)");
  }
  if ((info.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%03o", static_cast<unsigned>(info.st_mode & 0777));
    throw std::runtime_error("key file " + path + " has mode " + mode +
                             ": group and others must have no access; fix: chmod 600 " + path);
  }
  if (info.st_uid != ::geteuid() && info.st_uid != 0) {
    throw std::runtime_error("key file " + path + " belongs to uid " + std::to_string(info.st_uid) +
                             ", not to this user nor root; fix: chown $(id -u) " + path);
  }
  const std::string directory = parent_directory(path);
  struct stat parent {};
  if (::stat(directory.c_str(), &parent) == 0 && (parent.st_mode & 022) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%03o", static_cast<unsigned>(parent.st_mode & 0777));
    throw std::runtime_error("key file " + path + " is in directory " + directory + " of mode " +
                             mode + ": others could replace the key; fix: chmod go-w " + directory);
  }
  std::ifstream file(path);
  if (!file) throw std::runtime_error("key file " + path + " cannot be read");
  std::ostringstream content;
  content << file.rdbuf();
  std::string hex = content.str();
  while (!hex.empty() && std::isspace(static_cast<unsigned char>(hex.back()))) hex.pop_back();
  MacKey key{};
  if (hex.size() != 2 * key.size()) {
    throw std::runtime_error("key file " + path + " holds " + std::to_string(hex.size()) +
                             " characters; accepted: exactly 64 hex digits (`rcc keygen` writes one)");
  }
  for (std::size_t i = 0; i < key.size(); ++i) {
    const std::string pair = hex.substr(2 * i, 2);
    if (!std::isxdigit(static_cast<unsigned char>(pair[0])) ||
        !std::isxdigit(static_cast<unsigned char>(pair[1]))) {
      throw std::runtime_error("key file " + path + " is not 64 hex digits (character " +
                               std::to_string(2 * i) + ")");
    }
    key[i] = static_cast<uint8_t>(std::stoul(pair, nullptr, 16));
  }
  return key;
}

Mac hmac_sha256(const MacKey& key, const uint8_t* data, std::size_t size) {
  Mac mac{};
  unsigned int length = 0;
  if (HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()), data, size, mac.data(), &length) ==
          nullptr ||
      length != mac.size()) {
    throw std::runtime_error("HMAC-SHA256 failed (OpenSSL)");
  }
  return mac;
}

bool verify_trailing_mac(const MacKey& key, const uint8_t* data, std::size_t size) noexcept {
  if (data == nullptr || size <= kMacBytes) return false;
  try {
    const Mac expected = hmac_sha256(key, data, size - kMacBytes);
    return CRYPTO_memcmp(expected.data(), data + size - kMacBytes, kMacBytes) == 0;
  } catch (...) {
    return false;
  }
}

bool trailing_mac_is_zero(const uint8_t* data, std::size_t size) noexcept {
  if (data == nullptr || size < kMacBytes) return true;
  uint8_t any = 0;
  for (std::size_t i = size - kMacBytes; i < size; ++i) any |= data[i];
  return any == 0;
}

}  // namespace rcc::executive
