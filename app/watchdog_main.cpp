// pbvs_watchdog: the launcher's watchdog on each process's output channel
// (lib/runtime/output_watchdog.h). Counts the authentic messages (MAC checked with the run's
// key) of every watched channel; when one stays silent past its timeout it says which process
// stopped producing what, on stderr and once on PBVS_HEALTH, and exits 3, and sim/launch.sh
// stops the run naming it.

#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <iomanip>
#include <sstream>

#include <unistd.h>

#include "bus/bus_key.h"
#include "lcm_bridge/channels.h"
#include "bus/message_auth.h"
#include "bus/process_health.h"
#include "bus/clock_offset.h"
#include "lcm_bridge/lcm_codec.h"
#include "runtime/output_watchdog.h"
#include "runtime/process.h"

namespace {

constexpr const char* kName = "pbvs_watchdog";
constexpr const char* kUsage =
    R"(usage: pbvs_watchdog --watch NAME=CHANNEL[,NAME=CHANNEL...] [--min-timeout S]
                     [--periods N] [--startup S] [--lcm-url URL]

Exits 3, naming the process, once a watched channel has had no authentic message for
max(--min-timeout (default 2 s), --periods (default 20) x its measured median interval), or
none at all within --startup s (default 15). Messages are checked with the run's key from
$PBVS_BUS_KEY_FILE; without it every message counts (and it says so).
)";

std::vector<pbvs::WatchedOutput> ParseWatch(const std::string& text) {
  std::vector<pbvs::WatchedOutput> outputs;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
      throw pbvs::CommandLineError("--watch: expected NAME=CHANNEL, received '" + item + "'");
    }
    outputs.push_back({item.substr(0, eq), item.substr(eq + 1)});
  }
  if (outputs.empty()) throw pbvs::CommandLineError("--watch: expected NAME=CHANNEL[,...]");
  return outputs;
}

class Listener {
 public:
  Listener(pbvs::OutputWatchdog* watchdog, pbvs::ClockOffsetMonitor* clocks,
           const std::optional<pbvs::BusKey>& key)
      : watchdog_(watchdog), clocks_(clocks), key_(key) {}
  void OnMessage(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
    const int64_t now = pbvs::NowUtime();
    const auto* data = static_cast<const uint8_t*>(buffer->data);
    const std::size_t size = static_cast<std::size_t>(buffer->data_size);
    if (key_ && (size < pbvs::kAuthMacBytes ||
                 !pbvs::MessageMacMatches(*key_, channel, data, size))) {
      ++refused_;
      return;  // a rogue cannot keep a dead process looking alive, or skew the clocks
    }
    if (channel == pbvs::kHealthChannel) {
      // Every process's send stamp against this host's clock (bus/clock_offset.h).
      try {
        const auto health = pbvs::DecodeLcm<pbvs::process_health_t>(data, size);
        clocks_->Add(health.process.substr(0, 64) + " pid " + std::to_string(health.pid),
                     health.utime, now);
      } catch (const std::exception&) {
        ++refused_;
      }
      if (!watched_health_) return;
    }
    watchdog_->OnMessage(channel, now);
  }
  void set_watched_health(bool watched) { watched_health_ = watched; }
  int64_t refused() const { return refused_; }

 private:
  pbvs::OutputWatchdog* watchdog_;
  pbvs::ClockOffsetMonitor* clocks_;
  const std::optional<pbvs::BusKey>& key_;
  bool watched_health_ = false;
  int64_t refused_ = 0;
};

// "pbvs_tracker pid 7 +0.2 ms, ..." for the periodic line.
std::string DescribeClocks(const pbvs::ClockOffsetMonitor& clocks) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1);
  for (const pbvs::ClockOffset& c : clocks.Offsets()) {
    out << (out.tellp() > 0 ? ", " : "") << c.source << " " << std::showpos << c.offset_s * 1e3
        << std::noshowpos << " ms";
  }
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ProcessSpec spec{kName, kUsage, {"watch", "min-timeout", "periods", "startup"}, {}, ""};
  return pbvs::RunProcess(spec, argc, argv, [](const pbvs::CommandLine& cli, const std::string&) {
    const std::vector<pbvs::WatchedOutput> outputs = ParseWatch(cli.Get("watch", ""));
    pbvs::OutputWatchdogOptions options;
    options.min_timeout_s = cli.GetDouble("min-timeout", options.min_timeout_s);
    options.periods = cli.GetDouble("periods", options.periods);
    options.startup_s = cli.GetDouble("startup", options.startup_s);
    pbvs::OutputWatchdog watchdog(outputs, options, pbvs::NowUtime());
    std::string why;
    const std::optional<pbvs::BusKey> key = pbvs::LoadBusKeyFromEnvironment(&why);
    lcm::LCM lcm(pbvs::ResolveLcmUrl(cli));
    if (!lcm.good()) throw std::runtime_error("cannot open LCM");
    pbvs::ClockOffsetMonitor clocks;
    Listener listener(&watchdog, &clocks, key);
    bool health_watched = false;
    for (const pbvs::WatchedOutput& o : outputs) {
      lcm.subscribe(o.channel, &Listener::OnMessage, &listener);
      health_watched = health_watched || o.channel == pbvs::kHealthChannel;
    }
    listener.set_watched_health(health_watched);
    if (!health_watched) lcm.subscribe(pbvs::kHealthChannel, &Listener::OnMessage, &listener);
    const std::string source = std::string(kName) + " pid " + std::to_string(getpid());
    pbvs::MessageSigner signer(key, source, pbvs::RandomStreamId());
    std::cerr << kName << ": watching";
    for (const pbvs::WatchedOutput& o : outputs) std::cerr << " " << o.process << "=" << o.channel;
    std::cerr << " (timeout max(" << options.min_timeout_s << " s, " << options.periods
              << " x the measured interval); startup " << options.startup_s << " s"
              << (key ? "; MACs checked with the run's key" : "; " + why + ": every message counts")
              << ")" << std::endl;
    int64_t last_report = pbvs::NowUtime();
    while (!pbvs::ShutdownRequested()) {
      lcm.handleTimeout(100);
      const int64_t now = pbvs::NowUtime();
      if (const std::optional<std::string> fault = watchdog.Check(now)) {
        std::cerr << kName << ": FAULT: " << *fault << std::endl;
        pbvs::ProcessHealth health;
        health.utime = now;
        health.process = kName;
        health.pid = static_cast<int>(getpid());
        health.note = "FAULT: " + *fault;
        const std::vector<uint8_t> bytes =
            signer.Encode(pbvs::kHealthChannel, pbvs::ToLcm(health, 4096));
        lcm.publish(pbvs::kHealthChannel, bytes.data(), static_cast<unsigned>(bytes.size()));
        return 3;
      }
      for (const std::string& warning : clocks.TakeWarnings()) {
        // Said in the log and on the bus, where an operator watching lcm-spy sees it.
        std::cerr << kName << ": WARNING: " << warning << std::endl;
        pbvs::ProcessHealth health;
        health.utime = now;
        health.process = kName;
        health.pid = static_cast<int>(getpid());
        health.note = "WARNING: " + warning;
        const std::vector<uint8_t> bytes =
            signer.Encode(pbvs::kHealthChannel, pbvs::ToLcm(health, 4096));
        lcm.publish(pbvs::kHealthChannel, bytes.data(), static_cast<unsigned>(bytes.size()));
      }
      if (now - last_report > 10000000) {
        std::cerr << kName << ": clocks against this host's: " << DescribeClocks(clocks) << "\n";
        std::cerr << kName << ": " << watchdog.Describe(now)
                  << (listener.refused() > 0
                          ? "; " + std::to_string(listener.refused()) + " unauthentic refused"
                          : std::string())
                  << std::endl;
        last_report = now;
      }
    }
    std::cerr << kName << ": stopping; " << watchdog.Describe(pbvs::NowUtime()) << std::endl;
    return 0;
  });
}
