// pbvs_log_check: reads a recorded LCM log and checks the simulated sensors and the tracker
// against the simulator's truth: channel rates, image drops, encoders against true joints,
// tracked features against SIM_TRUTH. Prints a summary; exits 1 if an expectation fails.

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "config/command_line.h"
#include "runtime/process.h"
#include "evaluation/bus_log.h"
#include "evaluation/sensor_metrics.h"

namespace {

constexpr const char* kUsage = R"(usage: pbvs_log_check LOG [options]

options:
  --min-rate CH=HZ[,CH=HZ...]   fail if a channel's rate is below HZ (e.g. ROBOT_STATUS=95)
  --max-loss CH=F[,CH=F...]     fail if a channel lost more than the fraction F of its
                                messages (gaps in the publishers' auth_t sequence numbers)
  --max-track-rms PX            fail if the tracked-feature RMS error exceeds PX
  --max-track-max PX            fail if any tracked-feature error exceeds PX
  --max-encoder-error RAD       fail if any encoder reading is further than RAD from the truth
  --max-image-drops N           fail if more than N camera images are missing (sequence gaps)
  --json FILE                   write the figures as JSON
  --help
)";

struct Check {
  std::vector<std::string> failures;
  void Expect(bool ok, const std::string& what) {
    if (!ok) failures.push_back(what);
  }
};

int Run(const pbvs::CommandLine& cli) {
  const pbvs::BusLog log = pbvs::ReadBusLog(cli.positional()[0]);
  Check check;
  std::ostringstream json;
  json << std::setprecision(8) << "{\n  \"channels\": {";
  std::cout << "| channel | messages | invalid | rate (Hz) | lost (sequence) | reordered |\n"
               "|---|---|---|---|---|---|\n";
  bool first = true;
  for (const auto& [channel, record] : log.channels) {
    std::cout << "| " << channel << " | " << record.count << " | " << record.invalid << " | "
              << std::fixed << std::setprecision(1) << record.Rate() << " | "
              << record.sequence_lost << " of " << record.sequence_span << " ("
              << std::setprecision(2) << 100.0 * record.LossRate() << " %) | "
              << record.sequence_reordered << " |\n";
    json << (first ? "" : ",") << "\n    \"" << channel << "\": {\"count\": " << record.count
         << ", \"invalid\": " << record.invalid << ", \"rate_hz\": " << record.Rate()
         << ", \"sequence_span\": " << record.sequence_span << ", \"lost\": "
         << record.sequence_lost << ", \"loss_rate\": " << record.LossRate()
         << ", \"reordered\": " << record.sequence_reordered << "}";
    first = false;
    check.Expect(record.invalid == 0, channel + ": " + std::to_string(record.invalid) +
                                          " invalid messages (first: " + record.first_error +
                                          ")");
  }
  json << "\n  }";
  if (cli.Has("min-rate")) {
    std::stringstream list(cli.Get("min-rate", ""));
    std::string item;
    while (std::getline(list, item, ',')) {
      const size_t equals = item.find('=');
      if (equals == std::string::npos) {
        throw pbvs::CommandLineError("--min-rate: expected CH=HZ, received '" + item + "'");
      }
      const std::string channel = item.substr(0, equals);
      const double min_rate = pbvs::ParseNumber("min-rate", item.substr(equals + 1));
      const auto it = log.channels.find(channel);
      const double rate = it == log.channels.end() ? 0.0 : it->second.Rate();
      check.Expect(rate >= min_rate, channel + ": expected >= " + std::to_string(min_rate) +
                                         " Hz, received " + std::to_string(rate) + " Hz");
    }
  }
  if (cli.Has("max-loss")) {
    std::stringstream list(cli.Get("max-loss", ""));
    std::string item;
    while (std::getline(list, item, ',')) {
      const size_t equals = item.find('=');
      if (equals == std::string::npos) {
        throw pbvs::CommandLineError("--max-loss: expected CH=FRACTION, received '" + item + "'");
      }
      const std::string channel = item.substr(0, equals);
      const double max_loss = pbvs::ParseNumber("max-loss", item.substr(equals + 1));
      const auto it = log.channels.find(channel);
      check.Expect(it != log.channels.end() && it->second.sequence_span > 0,
                   channel + ": expected messages with sequence numbers, received none");
      if (it != log.channels.end()) {
        check.Expect(it->second.LossRate() <= max_loss,
                     channel + ": lost " + std::to_string(it->second.sequence_lost) + " of " +
                         std::to_string(it->second.sequence_span) + ", expected at most " +
                         std::to_string(max_loss) + " of them");
      }
    }
  }
  // Image drops: gaps in the camera's sequence numbers.
  int64_t image_drops = 0;
  for (size_t i = 1; i < log.images.size(); ++i) {
    image_drops += std::max<int64_t>(0, log.images[i].seq - log.images[i - 1].seq - 1);
  }
  std::cout << "\ncamera images: " << log.images.size() << " received, " << image_drops
            << " missing (sequence gaps)\n";
  json << ",\n  \"images\": {\"received\": " << log.images.size()
       << ", \"missing\": " << image_drops << "}";
  if (cli.Has("max-image-drops")) {
    const double max_drops = pbvs::ParseNumber("max-image-drops", cli.Get("max-image-drops", ""));
    check.Expect(image_drops <= max_drops, "images: " + std::to_string(image_drops) + " missing");
  }

  const pbvs::EncoderAccuracy encoders =
      pbvs::EvaluateEncoders(log.robot_status, log.robot_truth);
  std::cout << std::setprecision(6) << "encoders vs truth: " << encoders.samples
            << " samples, RMS " << encoders.rms_rad << " rad, max " << encoders.max_rad
            << " rad\n";
  json << ",\n  \"encoders\": {\"samples\": " << encoders.samples
       << ", \"rms_rad\": " << encoders.rms_rad << ", \"max_rad\": " << encoders.max_rad << "}";
  if (cli.Has("max-encoder-error")) {
    const double limit = pbvs::ParseNumber("max-encoder-error", cli.Get("max-encoder-error", ""));
    check.Expect(encoders.samples > 0, "encoders: no status with truth around it");
    check.Expect(encoders.max_rad <= limit,
                 "encoders: max error " + std::to_string(encoders.max_rad) + " rad");
  }

  const int width = log.images.empty() ? 640 : log.images.front().width;
  const int height = log.images.empty() ? 480 : log.images.front().height;
  const pbvs::TrackingAccuracy tracking =
      pbvs::EvaluateTracking(log.features, log.sim_truth, width, height);
  std::cout << std::setprecision(4) << "tracking vs truth: " << tracking.frames_matched
            << " frames (" << tracking.frames_unmatched << " without truth), "
            << tracking.features_compared << " features, RMS " << tracking.rms_px << " px, max "
            << tracking.max_px << " px, label swaps " << tracking.label_swaps << ", missed "
            << tracking.missed << ", found but not visible " << tracking.found_not_visible
            << "\n";
  for (const auto& [label, rms] : tracking.rms_px_per_label) {
    std::cout << "  label " << label << ": RMS " << rms << " px\n";
  }
  json << ",\n  \"tracking\": {\"frames\": " << tracking.frames_matched
       << ", \"features\": " << tracking.features_compared << ", \"rms_px\": " << tracking.rms_px
       << ", \"max_px\": " << tracking.max_px << ", \"label_swaps\": " << tracking.label_swaps
       << ", \"missed\": " << tracking.missed << "}";
  if (cli.Has("max-track-rms") || cli.Has("max-track-max")) {
    check.Expect(tracking.features_compared > 0, "tracking: no tracked feature with truth");
    check.Expect(tracking.label_swaps == 0,
                 "tracking: " + std::to_string(tracking.label_swaps) + " label swaps");
  }
  if (cli.Has("max-track-rms")) {
    const double limit = pbvs::ParseNumber("max-track-rms", cli.Get("max-track-rms", ""));
    check.Expect(tracking.rms_px <= limit,
                 "tracking: RMS " + std::to_string(tracking.rms_px) + " px");
  }
  if (cli.Has("max-track-max")) {
    const double limit = pbvs::ParseNumber("max-track-max", cli.Get("max-track-max", ""));
    check.Expect(tracking.max_px <= limit,
                 "tracking: max " + std::to_string(tracking.max_px) + " px");
  }
  json << ",\n  \"failures\": " << check.failures.size() << "\n}\n";
  if (cli.Has("json")) {
    std::ofstream out(cli.Get("json", ""));
    if (!out) throw std::runtime_error("cannot write '" + cli.Get("json", "") + "'");
    out << json.str();
  }
  for (const std::string& failure : check.failures) std::cout << "FAIL: " << failure << "\n";
  std::cout << (check.failures.empty() ? "log check passed\n" : "log check FAILED\n");
  return check.failures.empty() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ToolSpec spec{"pbvs_log_check", kUsage, {"min-rate", "max-loss", "max-track-rms", "max-track-max", "max-encoder-error",
                                 "max-image-drops", "json"}, {}, 1, 1, "one log file"};
  return pbvs::RunTool(spec, argc, argv, Run);
}
