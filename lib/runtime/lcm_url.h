#pragma once
// LCM URL options for processes that receive camera images. A 640 x 480 GRAY8 image is a
// 307 kB LCM message, larger than Linux's default socket receive buffer (~208 kB), so a
// receiver with the default buffer drops whole images -- and, on a udpm group, every socket
// receives every message sent to the group, so even the camera sim, which only subscribes to
// small messages, has its own images queued in its buffer. Raise the buffer with the
// recv_buf_size option, e.g.
//   udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608
// and let the kernel grant it: sysctl -w net.core.rmem_max=8388608.

#include <cstdint>
#include <string>

namespace pbvs {

// LCM's default URL (what an empty URL means).
inline constexpr const char* kLcmDefaultUrl = "udpm://239.255.76.67:7667?ttl=0";
// 8 MiB: room for ~25 queued images.
inline constexpr int64_t kImageReceiveBufferBytes = 8388608;
// The project's URL: LCM's default group, ttl=0, and the receive buffer above. A process
// uses it when neither --lcm-url nor LCM_DEFAULT_URL names one, so a process started by
// hand in its own shell does not drop images with the kernel's default buffer.
inline constexpr const char* kProjectLcmUrl =
    "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608";

// `url` (or LCM's default if empty) with recv_buf_size=bytes appended, unless it already sets
// recv_buf_size or is not a udpm:// URL (other providers do not take the option).
std::string WithReceiveBufferSize(const std::string& url,
                                  int64_t bytes = kImageReceiveBufferBytes);

// The warning, naming the sysctl, when the kernel's net.core.rmem_max (bytes) is below the
// receive buffer `url` asks for (the kernel then grants only rmem_max, silently); "" when
// it is not, when the URL asks for none, is not udpm:// or does not parse (opening it then
// fails with LCM's own error), or when rmem_max is unknown (<= 0).
std::string ReceiveBufferWarning(const std::string& url, int64_t rmem_max);

}  // namespace pbvs
