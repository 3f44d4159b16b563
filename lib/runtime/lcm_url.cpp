#include "runtime/lcm_url.h"

#include <stdexcept>

#include "runtime/network_check.h"

namespace pbvs {

std::string WithReceiveBufferSize(const std::string& url, int64_t bytes) {
  const std::string base = url.empty() ? std::string(kLcmDefaultUrl) : url;
  if (base.rfind("udpm://", 0) != 0) return base;
  if (base.find("recv_buf_size=") != std::string::npos) return base;
  std::string separator = base.find('?') == std::string::npos ? "?" : "&";
  if (base.back() == '?' || base.back() == '&') separator.clear();
  return base + separator + "recv_buf_size=" + std::to_string(bytes);
}

std::string ReceiveBufferWarning(const std::string& url, int64_t rmem_max) {
  if (rmem_max <= 0) return "";
  LcmUrlParts parts;
  try {
    parts = ParseLcmUrl(url);
  } catch (const std::invalid_argument&) {
    return "";
  }
  if (parts.recv_buf_size <= rmem_max) return "";
  return "the LCM URL asks for a receive buffer of " + std::to_string(parts.recv_buf_size) +
         " bytes but the kernel grants at most net.core.rmem_max = " + std::to_string(rmem_max) +
         ", so fewer camera images (307 kB each at 640x480) wait for this process when it is "
         "late, and the next ones are dropped; raise it with 'sudo sysctl -w "
         "net.core.rmem_max=" + std::to_string(parts.recv_buf_size) + "'";
}

}  // namespace pbvs
