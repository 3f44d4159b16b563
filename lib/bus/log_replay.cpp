#include "bus/log_replay.h"

#include <filesystem>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "bus/bus_key.h"
#include "bus/log_reader.h"
#include "lcm_bridge/channels.h"

namespace pbvs {

ReplaySummary ReplayLog(const std::string& input_path, const std::string& output_path,
                        ReplayedBus* bus, const ReplayOptions& options) {
  if (output_path == input_path) {
    throw std::runtime_error("replay: expected an output log other than the input, received '" +
                             output_path + "' for both");
  }
  if (options.tick_period_utime < 0) {
    throw std::invalid_argument("replay: tick_period_utime: expected >= 0 us, received " +
                                std::to_string(options.tick_period_utime));
  }
  LogReader in(input_path);
  LogWriter out(output_path);
  ReplaySummary summary;
  const auto write_all = [&](const std::vector<BusEvent>& events, int64_t timestamp) {
    for (const BusEvent& event : events) {
      if (event.channel == kHealthChannel) continue;  // the live process's, not the result
      out.Write(event.channel, event.data.data(), event.data.size(), timestamp);
      ++summary.events_written;
    }
  };
  const auto tick = [&](int64_t now) {
    write_all(bus->OnTick(now), now);
    ++summary.ticks;
  };
  int64_t next_tick = 0;
  LogRecord event;
  while (in.Next(&event)) {
    const int64_t now = event.timestamp;
    if (summary.events_read == 0) {
      summary.first_timestamp = now;
      next_tick = now;
    }
    summary.last_timestamp = now;
    ++summary.events_read;
    if (options.tick_period_utime == 0) {
      tick(now);
    } else {
      // A log is in receive order, but a timestamp may step back (another logger's clock): the
      // schedule never runs backwards, and the event is handled at its own timestamp.
      for (; next_tick <= now; next_tick += options.tick_period_utime) tick(next_tick);
    }
    if (options.copy_inputs && !bus->IsOutputChannel(event.channel)) {
      out.Write(event.channel, event.data.data(), event.data.size(), now);
      ++summary.events_copied;
    }
    if (!bus->IsInputChannel(event.channel)) continue;
    ++summary.input_events[event.channel];
    write_all(bus->OnMessage(event.channel, event.data.data(), event.data.size(), now), now);
  }
  write_all(bus->Flush(summary.last_timestamp), summary.last_timestamp);
  summary.log_problems = in.Problems();
  return summary;
}

BusEndpoint ReplayEndpoint(BusEndpointOptions options, const std::string& input_log,
                           const std::string& key_path, std::string* warning) {
  std::string path = key_path;
  if (path.empty()) {
    const std::filesystem::path beside = std::filesystem::path(input_log).parent_path() / "bus.key";
    if (std::filesystem::exists(beside)) path = beside.string();
  }
  warning->clear();
  std::optional<BusKey> key;
  if (path.empty()) {
    options.gate.require_authentication = false;
    *warning =
        "replaying without the run's bus key (no --bus-key, no bus.key beside the log): "
        "messages are not authenticated, so any a rogue publisher left in the log are used";
  } else {
    key = LoadBusKey(path);
  }
  return BusEndpoint(options, key, "no bus key for the replay", 0);
}

std::string DescribeReplay(const ReplaySummary& s) {
  std::ostringstream line;
  line.setf(std::ios::fixed);
  line.precision(3);
  line << s.events_read << " events over "
       << 1e-6 * static_cast<double>(s.last_timestamp - s.first_timestamp) << " s of log (";
  bool first = true;
  for (const auto& [channel, count] : s.input_events) {
    line << (first ? "" : ", ") << count << " " << channel;
    first = false;
  }
  if (first) line << "no input events";
  line << "), " << s.events_written << " messages written";
  if (s.events_copied > 0) line << ", " << s.events_copied << " input events copied";
  if (!s.log_problems.empty()) line << "; damaged input log: " << s.log_problems;
  return line.str();
}

}  // namespace pbvs
