#include "bus/bus_endpoint.h"

#include "lcm_bridge/channels.h"
#include "bus/stream_follower.h"
#include "lcm_bridge/lcm_codec.h"

namespace pbvs {
namespace {

uint64_t StreamIdOf(const BusEndpointOptions& options) {
  return options.stream_id != 0 ? options.stream_id : RandomStreamId();
}

std::string SourceOf(const BusEndpointOptions& options) {
  return options.process + " pid " + std::to_string(options.pid);
}

}  // namespace

BusEndpoint::BusEndpoint(const BusEndpointOptions& options, std::optional<BusKey> key,
                         std::string no_key_reason, int64_t start_utime)
    : options_(options),
      gate_(options.gate, key, std::move(no_key_reason)),
      signer_(key, SourceOf(options), StreamIdOf(options)),
      health_(options.process, options.pid, options.health_period_s, start_utime) {}

BusEndpoint BusEndpoint::FromEnvironment(const BusEndpointOptions& options, int64_t start_utime) {
  std::string why;
  std::optional<BusKey> key = LoadBusKeyFromEnvironment(&why);
  return BusEndpoint(options, key, why, start_utime);
}

std::optional<BusEvent> BusEndpoint::HealthIfDue(const std::string& note, int64_t now_utime) {
  if (!health_.Due(now_utime)) return std::nullopt;
  last_health_ = health_.Report(gate_, note, now_utime);
  return Encode(kHealthChannel,
                ToLcm(last_health_, options_.gate.limits.max_string_bytes));
}

std::string BusEndpoint::Describe() const {
  std::string text = gate_.has_key()
                         ? "messages signed and checked with the run's bus key, as " +
                               DescribeStream(signer_.stream_id(), signer_.source())
                         : gate_.no_key_reason() +
                               ": publishing unsigned messages" +
                               (options_.gate.require_authentication
                                    ? std::string(", refusing every message received")
                                    : std::string());
  if (!options_.gate.require_authentication) text += " (authentication not required here)";
  return text;
}

}  // namespace pbvs
