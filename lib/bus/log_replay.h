#pragma once
// Re-runs a process's bus adapter (EstimatorBus, ControllerBus: the ReplayedBus interface)
// on a recorded log (lcm-logger): the input channels' events, in log order, through the same
// adapter as the live process, as fast as possible and deterministically. The adapter's clock
// is the log: it is ticked on the log's time before each event (at the event's timestamp, or
// on a fixed period for a process that runs at its own rate, such as the controller's command
// rate), so its waits and timeouts expire as they would have live, and every output is written
// with the tick's or the event's timestamp. The wall clock is never read: two replays of one
// log write byte-identical output.

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "bus/bus_endpoint.h"

namespace pbvs {

// What a replay needs of a bus adapter; now_utime is the log's time.
class ReplayedBus {
 public:
  virtual ~ReplayedBus() = default;
  virtual bool IsInputChannel(const std::string& channel) const = 0;
  virtual bool IsOutputChannel(const std::string& channel) const = 0;
  virtual std::vector<BusEvent> OnMessage(const std::string& channel, const void* data,
                                          std::size_t size, int64_t now_utime) = 0;
  virtual std::vector<BusEvent> OnTick(int64_t now_utime) = 0;
  // At the end of the log: what is still pending, decided with what the log holds.
  virtual std::vector<BusEvent> Flush(int64_t /*now_utime*/) { return {}; }
};

struct ReplayOptions {
  // Also copy every input event except the adapter's own output channels (those of the
  // recorded run) to the output, so it is a complete log of the re-run (for the evaluation
  // tools).
  bool copy_inputs = false;
  // 0: one tick before each event, at its timestamp. > 0: ticks every tick_period_utime from
  // the first event on, each before the first event at or after it.
  int64_t tick_period_utime = 0;
};

struct ReplaySummary {
  int64_t events_read = 0;
  std::map<std::string, int64_t> input_events;  // per input channel
  int64_t ticks = 0;
  int64_t events_copied = 0;
  int64_t events_written = 0;   // the adapter's outputs (not its PBVS_HEALTH)
  int64_t first_timestamp = 0;  // us, log time of the first and last event read
  int64_t last_timestamp = 0;
  std::string log_problems;  // what the bounded reader skipped (bus/log_reader.h), "" if none
};

// Replays `input_path` through `bus` into a new log at `output_path` (overwritten). The input
// is read with every length bounded (bus/log_reader.h): damaged events are skipped and
// reported in the summary. The adapter's PBVS_HEALTH reports are not written. Throws
// std::runtime_error if a file cannot be opened or written, or if the output is the input.
ReplaySummary ReplayLog(const std::string& input_path, const std::string& output_path,
                        ReplayedBus* bus, const ReplayOptions& options = {});

// The endpoint a replay checks the log's messages with: the recorded run's key (key_path,
// else bus.key beside the input log) so that the replay refuses exactly what the live process
// did. Without either, authentication is off and *warning says what that means; else it is
// cleared. The health schedule starts at log time 0. Throws as LoadBusKey for a bad key file.
BusEndpoint ReplayEndpoint(BusEndpointOptions options, const std::string& input_log,
                           const std::string& key_path, std::string* warning);

// "N events over T s of log (a ROBOT_STATUS, b IMAGE_FEATURES), k messages written".
std::string DescribeReplay(const ReplaySummary& summary);

}  // namespace pbvs
