#include "estimator_node/replay.h"

#include <sstream>
#include <stdexcept>

#include "bus/log_reader.h"

namespace pbvs {

ReplaySummary ReplayLog(const std::string& input_path, const std::string& output_path,
                        EstimatorBus* bus, const ReplayOptions& options) {
  if (output_path == input_path) {
    throw std::runtime_error("replay: expected an output log other than the input, received '" +
                             output_path + "' for both");
  }
  LogReader in(input_path);
  LogWriter out(output_path);
  ReplaySummary summary;
  auto write_all = [&](const std::vector<BusEvent>& events, int64_t timestamp) {
    for (const BusEvent& event : events) {
      if (event.channel == kHealthChannel) continue;  // the live process's, not the estimate
      out.Write(event.channel, event.data.data(), event.data.size(), timestamp);
      ++summary.events_written;
    }
  };
  LogRecord event;
  while (in.Next(&event)) {
    const int64_t now = event.timestamp;
    if (summary.events_read == 0) summary.first_timestamp = now;
    summary.last_timestamp = now;
    ++summary.events_read;
    write_all(bus->OnTick(now), now);
    if (options.copy_inputs && !EstimatorBus::IsOutputChannel(event.channel)) {
      out.Write(event.channel, event.data.data(), event.data.size(), now);
      ++summary.events_copied;
    }
    if (!EstimatorBus::IsInputChannel(event.channel)) continue;
    if (event.channel == kRobotStatusChannel) ++summary.robot_status_events;
    if (event.channel == kImageFeaturesChannel) ++summary.image_features_events;
    write_all(bus->OnMessage(event.channel, event.data.data(), event.data.size(), now), now);
  }
  // Frames still waiting at the end of the log are decided with what the log holds.
  write_all(bus->Flush(summary.last_timestamp), summary.last_timestamp);
  summary.log_problems = in.Problems();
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
  if (!s.log_problems.empty()) line << "; damaged input log: " << s.log_problems;
  return line.str();
}

}  // namespace pbvs
