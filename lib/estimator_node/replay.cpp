#include "estimator_node/replay.h"

#include <sstream>
#include <stdexcept>

#include <lcm/lcm-cpp.hpp>

namespace pbvs {
namespace {

void Write(lcm::LogFile* out, const std::string& path, const std::string& channel, const void* data,
           int32_t size, int64_t timestamp) {
  lcm::LogEvent event{};
  event.timestamp = timestamp;
  event.channel = channel;
  event.datalen = size;
  event.data = const_cast<void*>(data);  // writeEvent only reads it
  if (out->writeEvent(&event) != 0) {
    throw std::runtime_error("replay: cannot write to the log '" + path + "'");
  }
}

}  // namespace

ReplaySummary ReplayLog(const std::string& input_path, const std::string& output_path,
                        EstimatorBus* bus, const ReplayOptions& options) {
  lcm::LogFile in(input_path, "r");
  if (!in.good()) {
    throw std::runtime_error("replay: cannot open the log '" + input_path +
                             "': expected a file written by lcm-logger");
  }
  if (output_path == input_path) {
    throw std::runtime_error("replay: expected an output log other than the input, received '" +
                             output_path + "' for both");
  }
  lcm::LogFile out(output_path, "w");
  if (!out.good()) {
    throw std::runtime_error("replay: cannot create the log '" + output_path + "'");
  }
  ReplaySummary summary;
  auto write_all = [&](const std::vector<BusEvent>& events, int64_t timestamp) {
    for (const BusEvent& event : events) {
      Write(&out, output_path, event.channel, event.data.data(),
            static_cast<int32_t>(event.data.size()), timestamp);
      ++summary.events_written;
    }
  };
  while (const lcm::LogEvent* event = in.readNextEvent()) {
    const int64_t now = event->timestamp;
    if (summary.events_read == 0) summary.first_timestamp = now;
    summary.last_timestamp = now;
    ++summary.events_read;
    write_all(bus->OnTick(now), now);
    if (options.copy_inputs && !EstimatorBus::IsOutputChannel(event->channel)) {
      Write(&out, output_path, event->channel, event->data, event->datalen, now);
      ++summary.events_copied;
    }
    if (!EstimatorBus::IsInputChannel(event->channel)) continue;
    if (event->channel == kRobotStatusChannel) ++summary.robot_status_events;
    if (event->channel == kImageFeaturesChannel) ++summary.image_features_events;
    write_all(bus->OnMessage(event->channel, event->data, static_cast<size_t>(event->datalen), now),
              now);
  }
  // Frames still waiting at the end of the log are decided with what the log holds.
  write_all(bus->Flush(summary.last_timestamp), summary.last_timestamp);
  return summary;
}

std::string DescribeReplay(const ReplaySummary& s) {
  std::ostringstream line;
  line.setf(std::ios::fixed);
  line.precision(3);
  line << s.events_read << " events over "
       << 1e-6 * static_cast<double>(s.last_timestamp - s.first_timestamp) << " s of log ("
       << s.robot_status_events << " ROBOT_STATUS, " << s.image_features_events
       << " IMAGE_FEATURES), " << s.events_written << " estimator messages written";
  if (s.events_copied > 0) line << ", " << s.events_copied << " input events copied";
  return line.str();
}

}  // namespace pbvs
