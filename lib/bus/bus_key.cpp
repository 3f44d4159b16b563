#include "bus/bus_key.h"

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace pbvs {
namespace {

void FillRandom(void* out, std::size_t bytes) {
  auto* p = static_cast<uint8_t*>(out);
  std::size_t done = 0;
  while (done < bytes) {
    const ssize_t got = getrandom(p + done, bytes - done, 0);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("getrandom failed: ") + std::strerror(errno));
    }
    done += static_cast<std::size_t>(got);
  }
}

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string Octal(mode_t mode) {
  std::ostringstream out;
  out << "0" << std::oct << (mode & 0777);
  return out.str();
}

}  // namespace

BusKey LoadBusKey(const std::string& path) {
  struct stat info {};
  if (stat(path.c_str(), &info) != 0) {
    throw std::runtime_error("bus key file '" + path + "': cannot read it (" +
                             std::strerror(errno) + ")");
  }
  if (!S_ISREG(info.st_mode)) {
    throw std::runtime_error("bus key file '" + path + "': expected a regular file");
  }
  if ((info.st_mode & 077) != 0) {
    throw std::runtime_error("bus key file '" + path + "': expected mode 0600 (owner only), " +
                             "received " + Octal(info.st_mode) +
                             ": anyone who can read it can command the arm; chmod 600 it");
  }
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) {
    throw std::runtime_error("bus key file '" + path + "': cannot read it");
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  BusKey key;
  bool hex = text.size() == 2 * kBusKeyBytes;
  for (std::size_t i = 0; hex && i < kBusKeyBytes; ++i) {
    const int high = HexDigit(text[2 * i]);
    const int low = HexDigit(text[2 * i + 1]);
    if (high < 0 || low < 0) {
      hex = false;
      break;
    }
    key.bytes[i] = static_cast<uint8_t>(high * 16 + low);
  }
  if (!hex) {
    throw std::runtime_error("bus key file '" + path + "': expected " +
                             std::to_string(2 * kBusKeyBytes) + " hex digits, received " +
                             std::to_string(text.size()) +
                             " characters (create one with pbvs_bus_key FILE)");
  }
  return key;
}

BusKey CreateBusKeyFile(const std::string& path) {
  BusKey key;
  FillRandom(key.bytes.data(), key.bytes.size());
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    throw std::runtime_error("bus key file '" + path + "': cannot create it (" +
                             std::strerror(errno) + ")");
  }
  static const char* digits = "0123456789abcdef";
  std::string text;
  for (const uint8_t byte : key.bytes) {
    text += digits[byte >> 4];
    text += digits[byte & 0xF];
  }
  text += '\n';
  const ssize_t written = write(fd, text.data(), text.size());
  const bool ok = written == static_cast<ssize_t>(text.size()) && fsync(fd) == 0;
  close(fd);
  if (!ok) throw std::runtime_error("bus key file '" + path + "': cannot write it");
  return key;
}

std::optional<BusKey> LoadBusKeyFromEnvironment(std::string* why) {
  const char* path = std::getenv(kBusKeyFileEnv);
  if (path == nullptr || *path == '\0') {
    if (why != nullptr) {
      *why = std::string("no bus key: ") + kBusKeyFileEnv +
             " is not set (sim/launch.sh sets it; or create one with pbvs_bus_key FILE)";
    }
    return std::nullopt;
  }
  return LoadBusKey(path);
}

uint64_t RandomStreamId() {
  uint64_t id = 0;
  while (id == 0) FillRandom(&id, sizeof(id));
  return id;
}

}  // namespace pbvs
