#pragma once
// Start-up checks of what LCM multicast needs from the network, as warnings that name the
// fix: a route for the multicast group (without one LCM cannot send), a ttl and an interface
// that reach the other hosts when the processes are spread over several, and a receive
// buffer that holds enough camera images. Free of the system: the caller reads /proc
// (app/net_check_main.cpp) and hands over the facts.

#include <cstdint>
#include <string>
#include <vector>

namespace pbvs {

struct LcmUrlParts {
  std::string provider;       // "udpm"
  std::string group;          // dotted quad, e.g. 239.255.76.67
  int port = 0;
  int ttl = 0;                // LCM's default 0: never leaves the host
  int64_t recv_buf_size = 0;  // bytes asked for, 0 = the kernel's default
};

// Parses udpm://GROUP:PORT?opt=v&... ("" is LCM's default URL). Throws std::invalid_argument
// ("LCM URL: expected ..., received '...'") for anything else.
LcmUrlParts ParseLcmUrl(const std::string& url);

struct Ipv4Route {
  std::string interface;
  uint32_t destination = 0;  // host byte order
  uint32_t mask = 0;         // host byte order
  bool up = false;
};

// The table of /proc/net/route (header line first). Lines that do not parse are skipped.
std::vector<Ipv4Route> ParseProcNetRoute(const std::string& text);

struct NetworkFacts {
  std::vector<Ipv4Route> routes;
  int64_t rmem_max = 0;      // net.core.rmem_max, bytes
  int64_t rmem_default = 0;  // net.core.rmem_default, bytes
};

struct NetworkNeeds {
  bool images = false;        // this host receives CAMERA_IMAGE
  int64_t image_bytes = 0;    // one image's message, bytes
  bool several_hosts = false; // the run is spread over hosts
};

// A receiver late by 100 ms (a stall the loop rides through) at 30 Hz has 3 images queued
// while the 4th arrives: the buffer must hold 4.
inline constexpr int kImagesBuffered = 4;

// Warnings, each naming the fix; none when all is well.
std::vector<std::string> NetworkWarnings(const LcmUrlParts& url, const NetworkFacts& facts,
                                         const NetworkNeeds& needs);

// The interface the kernel sends to `group` by (longest-prefix route that is up), "" if none.
std::string RouteInterface(const std::vector<Ipv4Route>& routes, uint32_t group);

}  // namespace pbvs
