#pragma once
// The run's bus key: 32 random bytes that every process of one run shares and nothing else
// has, the HMAC key of every message's auth_t (bus/message_auth.h; docs/DESIGN.md,
// "Authentication"). sim/launch.sh creates a fresh one per run (pbvs_bus_key) in the run
// directory and passes its path to every process in PBVS_BUS_KEY_FILE.
//
// The file holds the key as 64 hex digits (and an optional newline) and must be readable by
// its owner only (mode 0600 or 0400): a key others can read authenticates nothing.

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace pbvs {

inline constexpr char kBusKeyFileEnv[] = "PBVS_BUS_KEY_FILE";
inline constexpr std::size_t kBusKeyBytes = 32;

struct BusKey {
  std::array<uint8_t, kBusKeyBytes> bytes{};
};

// Reads a key file. Throws std::runtime_error naming the file if it cannot be read, is
// readable or writable by group or others, or does not hold exactly 64 hex digits.
BusKey LoadBusKey(const std::string& path);

// Writes a fresh random key (getrandom) to a new file with mode 0600. Throws
// std::runtime_error if the file exists or cannot be written.
BusKey CreateBusKeyFile(const std::string& path);

// The key named by $PBVS_BUS_KEY_FILE: nullopt (with *why saying so) if the variable is unset
// or empty; a file that is named but unusable throws, as LoadBusKey.
std::optional<BusKey> LoadBusKeyFromEnvironment(std::string* why);

// 64 random bits (getrandom), e.g. a publisher's stream id.
uint64_t RandomStreamId();

}  // namespace pbvs
