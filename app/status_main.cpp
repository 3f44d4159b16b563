// pbvs_status: the run's live status line (lib/monitor/run_status.h). Once a period it
// prints elapsed / duration, the controller's state and reason, the estimator's status,
// features used and pose age, the model's largest std, the image-to-command delay and what
// the processes refused or never received: on a terminal it rewrites one line (cut to the
// terminal's width), into a file or pipe it appends one line per period. With --status-file
// it also writes the same summary as JSON (replaced atomically each period) for scripts.
// sim/launch.sh starts it.

#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <optional>
#include <string>

#include "bus/bus_key.h"
#include "config/bus_config.h"
#include "monitor/run_status.h"
#include "monitor/status_bus.h"
#include "runtime/process.h"
#include "runtime/rate_limited_log.h"
#include "runtime/timed_log.h"

namespace {

constexpr const char* kName = "pbvs_status";
constexpr const char* kUsage =
    R"(usage: pbvs_status [--duration S] [--period S] [--status-file FILE] [--config BUS_YAML]
                   [--lcm-url URL]

Prints the run's status once per --period (default 1 s): elapsed/duration, controller state
and reason, estimator status, features used, pose age, model std (max), image-to-command
delay, messages refused and images never received. On a terminal the line is rewritten in
place; otherwise one line per period is appended. --status-file FILE: the same as JSON,
replaced atomically every period. Elapsed time counts from $PBVS_RUN_START_UTIME (set by
sim/launch.sh), else from this process's start. Messages are checked with the run's key
($PBVS_BUS_KEY_FILE) and the bus contract of --config (default config/bus.yaml).
)";

void WriteAtomically(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    out << text << "\n";
    if (!out) throw std::runtime_error("--status-file: cannot write '" + temporary + "'");
  }
  std::filesystem::rename(temporary, path);
}

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ProcessSpec spec{kName, kUsage, {"duration", "period", "status-file"}, {},
                               "bus.yaml"};
  return pbvs::RunProcess(spec, argc, argv, [](const pbvs::CommandLine& cli,
                                               const std::string& config_path) {
    std::optional<double> duration;
    if (cli.Has("duration")) duration = cli.GetDouble("duration", 0.0, 0.0);
    const double period_s = cli.GetDouble("period", 1.0, 0.05);
    const std::string status_file = cli.Get("status-file", "");
    const pbvs::BusConfig bus = pbvs::LoadBusConfig(config_path);
    const int64_t start = pbvs::RunStartUtime();
    pbvs::RunStatus status(pbvs::RunStatusOptions{}, start, duration);
    std::string why;
    std::optional<pbvs::BusKey> key = pbvs::LoadBusKeyFromEnvironment(&why);
    const bool have_key = key.has_value();
    pbvs::StatusBus status_bus(&status, bus.gate, std::move(key), why);
    lcm::LCM lcm(pbvs::ResolveLcmUrl(cli));
    if (!lcm.good()) throw std::runtime_error("cannot open LCM (url '" + pbvs::ResolveLcmUrl(cli) + "')");
    pbvs::RateLimitedLog log(&std::cerr, std::string(kName) + ": ");
    struct Receiver {
      pbvs::StatusBus* bus;
      pbvs::RateLimitedLog* log;
      void On(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
        const int64_t now = pbvs::NowUtime();
        const std::string refused = bus->OnMessage(channel, buffer->data, buffer->data_size, now);
        if (!refused.empty()) log->Log(channel, "refused " + refused, now);
      }
    } receiver{&status_bus, &log};
    for (const std::string& channel : pbvs::StatusBus::Channels()) {
      lcm.subscribe(channel, &Receiver::On, &receiver);
    }
    std::cerr << kName << ": every " << period_s << " s"
              << (status_file.empty() ? "" : ", JSON to " + status_file)
              << (have_key ? "; messages checked with the run's key" : "; " + why +
                                                                          ": every message is refused")
              << std::endl;
    const bool terminal = isatty(STDOUT_FILENO) == 1;
    const int64_t period_utime = static_cast<int64_t>(period_s * 1e6);
    int64_t next = pbvs::NowUtime() + period_utime;
    while (!pbvs::ShutdownRequested()) {
      const int64_t now = pbvs::NowUtime();
      if (now < next) {
        lcm.handleTimeout(static_cast<int>(std::max<int64_t>(1, (next - now) / 1000)));
        continue;
      }
      next += period_utime;
      if (next < now) next = now + period_utime;  // after a stall: no burst of lines
      const pbvs::RunStatusSnapshot snapshot = status.Take(now);
      const std::string line = pbvs::FormatStatusLine(snapshot);
      if (terminal) {
        // One line, rewritten in place: cut to the terminal's width, since a wrapped line
        // cannot be rewritten by a carriage return.
        winsize size{};
        const bool known = ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 1;
        const size_t width = known ? static_cast<size_t>(size.ws_col) - 1 : line.size();
        std::cout << "\r\033[K" << line.substr(0, width) << std::flush;
      } else {
        std::cout << pbvs::LogLinePrefix(now, start) << line << std::endl;
      }
      if (!status_file.empty()) WriteAtomically(status_file, pbvs::StatusJson(snapshot));
    }
    if (terminal) std::cout << "\n";
    return 0;
  });
}
