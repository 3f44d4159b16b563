#pragma once
// The one place a process's bus adapter meets LCM: LiveBus hands the raw bytes of every
// subscribed message to the adapter (which gates, decodes and counts them, so no generated
// decoder sees an unchecked buffer) and publishes what the adapter returns.
//   pbvs::LiveBus<pbvs::ControllerBus> live(&lcm, &bus);
//   lcm.subscribe(channel, &pbvs::LiveBus<pbvs::ControllerBus>::OnMessage, &live);

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "bus/bus_endpoint.h"
#include "runtime/process.h"

namespace pbvs {

// Publishes each event; returns how many LCM refused (0 when all went out).
inline int PublishAll(lcm::LCM* lcm, const std::vector<BusEvent>& events) {
  int failures = 0;
  for (const BusEvent& event : events) {
    if (lcm->publish(event.channel, event.data.data(), static_cast<unsigned>(event.data.size())) !=
        0) {
      ++failures;
    }
  }
  return failures;
}

// Handles the messages already waiting, at most max_messages of them (a flood cannot hold the
// caller's tick back), without blocking; returns how many were handled. A periodic tick calls
// it first, so that after a stall of the process it judges its inputs' age on the newest
// messages rather than on the ones from before the stall. Throws std::runtime_error if LCM's
// receive fails.
inline int DrainPending(lcm::LCM* lcm, int max_messages) {
  int handled = 0;
  while (handled < max_messages) {
    const int result = lcm->handleTimeout(0);
    if (result < 0) {
      if (ShutdownRequested()) break;  // a signal interrupted the wait
      throw std::runtime_error("LCM receive failed");
    }
    if (result == 0) break;
    ++handled;
  }
  return handled;
}

// Adapter: std::vector<BusEvent> OnMessage(const std::string& channel, const void* data,
// std::size_t size, int64_t now_utime).
template <typename Adapter>
class LiveBus {
 public:
  LiveBus(lcm::LCM* lcm, Adapter* adapter) : lcm_(lcm), adapter_(adapter) {}

  void OnMessage(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
    Publish(adapter_->OnMessage(channel, buffer->data, static_cast<std::size_t>(buffer->data_size),
                                NowUtime()));
  }
  void Publish(const std::vector<BusEvent>& events) { PublishAll(lcm_, events); }

 private:
  lcm::LCM* lcm_;
  Adapter* adapter_;
};

}  // namespace pbvs
