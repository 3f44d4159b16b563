#include "bus/message_auth.h"

#include <openssl/core_names.h>
#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/params.h>

#include <algorithm>
#include <memory>
#include <stdexcept>

namespace pbvs {
namespace {

struct MacDeleter {
  void operator()(EVP_MAC* mac) const { EVP_MAC_free(mac); }
  void operator()(EVP_MAC_CTX* ctx) const { EVP_MAC_CTX_free(ctx); }
};

EVP_MAC* HmacAlgorithm() {
  // Fetched once (thread-safe static initialisation), kept for the process's life.
  static const std::unique_ptr<EVP_MAC, MacDeleter> hmac(EVP_MAC_fetch(nullptr, "HMAC", nullptr));
  if (!hmac) throw std::runtime_error("OpenSSL: HMAC is not available");
  return hmac.get();
}

}  // namespace

MessageMac ComputeMessageMac(const BusKey& key, const std::string& channel, const uint8_t* data,
                             std::size_t size) {
  if (size < kAuthMacBytes) {
    throw std::invalid_argument("ComputeMessageMac: expected at least " +
                                std::to_string(kAuthMacBytes) + " bytes, received " +
                                std::to_string(size));
  }
  std::unique_ptr<EVP_MAC_CTX, MacDeleter> ctx(EVP_MAC_CTX_new(HmacAlgorithm()));
  char digest[] = "SHA256";
  const OSSL_PARAM params[] = {
      OSSL_PARAM_construct_utf8_string(OSSL_MAC_PARAM_DIGEST, digest, 0), OSSL_PARAM_construct_end()};
  const uint8_t separator = 0;
  MessageMac mac{};
  std::size_t length = 0;
  if (!ctx || EVP_MAC_init(ctx.get(), key.bytes.data(), key.bytes.size(), params) != 1 ||
      EVP_MAC_update(ctx.get(), reinterpret_cast<const uint8_t*>(channel.data()),
                     channel.size()) != 1 ||
      EVP_MAC_update(ctx.get(), &separator, 1) != 1 ||
      EVP_MAC_update(ctx.get(), data, size - kAuthMacBytes) != 1 ||
      EVP_MAC_final(ctx.get(), mac.data(), &length, mac.size()) != 1 || length != mac.size()) {
    throw std::runtime_error("OpenSSL: HMAC-SHA256 failed");
  }
  return mac;
}

bool MessageMacMatches(const BusKey& key, const std::string& channel, const uint8_t* data,
                       std::size_t size) {
  if (size < kAuthMacBytes) return false;
  const MessageMac expected = ComputeMessageMac(key, channel, data, size);
  return CRYPTO_memcmp(expected.data(), data + size - kAuthMacBytes, kAuthMacBytes) == 0;
}

MessageSigner::MessageSigner(std::optional<BusKey> key, std::string source, uint64_t stream_id)
    : key_(std::move(key)), source_(std::move(source)), stream_id_(stream_id) {}

void MessageSigner::Seal(const std::string& channel, std::vector<uint8_t>* bytes) const {
  if (!key_) return;  // the encoder wrote a zero MAC
  const MessageMac mac = ComputeMessageMac(*key_, channel, bytes->data(), bytes->size());
  std::copy(mac.begin(), mac.end(), bytes->end() - static_cast<std::ptrdiff_t>(kAuthMacBytes));
}

}  // namespace pbvs
