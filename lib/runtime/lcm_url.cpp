#include "runtime/lcm_url.h"

namespace pbvs {

std::string WithReceiveBufferSize(const std::string& url, int64_t bytes) {
  const std::string base = url.empty() ? std::string(kLcmDefaultUrl) : url;
  if (base.rfind("udpm://", 0) != 0) return base;
  if (base.find("recv_buf_size=") != std::string::npos) return base;
  std::string separator = base.find('?') == std::string::npos ? "?" : "&";
  if (base.back() == '?' || base.back() == '&') separator.clear();
  return base + separator + "recv_buf_size=" + std::to_string(bytes);
}

}  // namespace pbvs
