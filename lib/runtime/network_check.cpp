#include "runtime/network_check.h"

#include <arpa/inet.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace pbvs {
namespace {

constexpr uint32_t kRtfUp = 0x0001;  // RTF_UP of /proc/net/route's Flags

std::invalid_argument BadUrl(const std::string& url, const std::string& what) {
  return std::invalid_argument("LCM URL: expected udpm://GROUP:PORT[?ttl=N&recv_buf_size=B] " +
                               what + ", received '" + url + "'");
}

int PrefixLength(uint32_t mask) {
  int n = 0;
  while (mask & 0x80000000u) {
    ++n;
    mask <<= 1;
  }
  return n;
}

}  // namespace

LcmUrlParts ParseLcmUrl(const std::string& text) {
  const std::string url = text.empty() ? "udpm://239.255.76.67:7667?ttl=0" : text;
  LcmUrlParts parts;
  const std::size_t scheme = url.find("://");
  if (scheme == std::string::npos) throw BadUrl(url, "(no scheme)");
  parts.provider = url.substr(0, scheme);
  if (parts.provider != "udpm") throw BadUrl(url, "(only udpm is checked)");
  const std::string rest = url.substr(scheme + 3);
  const std::size_t query = rest.find('?');
  const std::string address = rest.substr(0, query);
  const std::size_t colon = address.rfind(':');
  parts.group = address.substr(0, colon);
  in_addr group{};
  if (colon == std::string::npos || inet_aton(parts.group.c_str(), &group) == 0) {
    throw BadUrl(url, "(GROUP a dotted IPv4 multicast address)");
  }
  if ((ntohl(group.s_addr) >> 28) != 0xE) throw BadUrl(url, "(GROUP in 224.0.0.0/4)");
  try {
    parts.port = std::stoi(address.substr(colon + 1));
  } catch (const std::exception&) {
    throw BadUrl(url, "(PORT a number)");
  }
  if (query == std::string::npos) return parts;
  std::istringstream options(rest.substr(query + 1));
  for (std::string option; std::getline(options, option, '&');) {
    const std::size_t eq = option.find('=');
    const std::string key = option.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : option.substr(eq + 1);
    try {
      if (key == "ttl") parts.ttl = std::stoi(value);
      if (key == "recv_buf_size") parts.recv_buf_size = std::stoll(value);
    } catch (const std::exception&) {
      throw BadUrl(url, "(" + key + " a number)");
    }
  }
  return parts;
}

std::vector<Ipv4Route> ParseProcNetRoute(const std::string& text) {
  std::vector<Ipv4Route> routes;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string iface, dest, gateway, flags, refcnt, use, metric, mask;
    if (!(fields >> iface >> dest >> gateway >> flags >> refcnt >> use >> metric >> mask)) continue;
    try {
      Ipv4Route route;
      route.interface = iface;
      // The kernel prints the addresses in network byte order as a native (little-endian) hex.
      route.destination = ntohl(static_cast<uint32_t>(std::stoul(dest, nullptr, 16)));
      route.mask = ntohl(static_cast<uint32_t>(std::stoul(mask, nullptr, 16)));
      route.up = (std::stoul(flags, nullptr, 16) & kRtfUp) != 0;
      routes.push_back(route);
    } catch (const std::exception&) {
      continue;
    }
  }
  return routes;
}

std::string RouteInterface(const std::vector<Ipv4Route>& routes, uint32_t group) {
  int best = -1;
  std::string interface;
  for (const Ipv4Route& r : routes) {
    if (!r.up || (group & r.mask) != (r.destination & r.mask)) continue;
    const int length = PrefixLength(r.mask);
    if (length > best) {
      best = length;
      interface = r.interface;
    }
  }
  return interface;
}

std::vector<std::string> NetworkWarnings(const LcmUrlParts& url, const NetworkFacts& facts,
                                         const NetworkNeeds& needs) {
  std::vector<std::string> warnings;
  in_addr group{};
  inet_aton(url.group.c_str(), &group);
  const std::string interface = RouteInterface(facts.routes, ntohl(group.s_addr));
  if (interface.empty()) {
    warnings.push_back("no route for the multicast group " + url.group +
                       ": LCM cannot send (fix: sudo ip route add 224.0.0.0/4 dev IFACE, IFACE the "
                       "interface to the other hosts, or lo on one host)");
  }
  if (needs.several_hosts) {
    if (url.ttl < 1) {
      warnings.push_back("ttl=" + std::to_string(url.ttl) +
                         " keeps every message on this host: the other hosts hear nothing (fix: "
                         "the same --lcm-url with ttl=1 on every host, e.g. udpm://" +
                         url.group + ":" + std::to_string(url.port) +
                         "?ttl=1&recv_buf_size=8388608)");
    }
    if (interface == "lo") {
      warnings.push_back("multicast to " + url.group +
                         " leaves by lo: the other hosts hear nothing (fix: sudo ip route replace "
                         "224.0.0.0/4 dev IFACE, the interface to the other hosts)");
    }
  }
  if (needs.images && needs.image_bytes > 0) {
    const int64_t buffer = url.recv_buf_size > 0 ? std::min(url.recv_buf_size, facts.rmem_max)
                                                 : facts.rmem_default;
    const int64_t needed = kImagesBuffered * needs.image_bytes;
    if (buffer < needed) {
      std::ostringstream w;
      w << "the receive buffer (" << buffer << " bytes: "
        << (url.recv_buf_size > 0 ? "recv_buf_size " + std::to_string(url.recv_buf_size) +
                                        " capped by net.core.rmem_max " +
                                        std::to_string(facts.rmem_max)
                                  : "net.core.rmem_default, the URL asks for none")
        << ") holds fewer than " << kImagesBuffered << " images of " << needs.image_bytes
        << " bytes: images are dropped whenever a receiver is late (fix: sudo sysctl -w "
           "net.core.rmem_max=8388608 and recv_buf_size=8388608 in the LCM URL)";
      warnings.push_back(w.str());
    }
  }
  return warnings;
}

}  // namespace pbvs
