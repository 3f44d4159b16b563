#include "runtime/process.h"

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>

#include "runtime/lcm_url.h"
#include "runtime/timed_log.h"

namespace pbvs {
namespace {

std::atomic<bool> g_shutdown{false};
// The running process's name (RunProcess's spec), for the lines said outside its body.
std::string g_process_name = "pbvs";

void OnSignal(int) { g_shutdown.store(true); }

// net.core.rmem_max in bytes, 0 if it cannot be read.
int64_t KernelReceiveBufferMax() {
  std::ifstream file("/proc/sys/net/core/rmem_max");
  int64_t bytes = 0;
  return (file >> bytes) ? bytes : 0;
}

int64_t ClockUtime(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

// The one place an exception becomes an exit: a command-line error is the caller's (exit 2,
// with the usage), anything else the run's (exit 1).
int Guarded(const std::string& name, const std::string& usage, const std::function<int()>& body) {
  try {
    return body();
  } catch (const CommandLineError& e) {
    std::cerr << name << ": " << e.what() << "\n\n" << usage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

std::string ResolveLcmUrl(const CommandLine& cli) {
  std::string url;
  if (cli.Has("lcm-url")) {
    url = cli.Get("lcm-url", "");
  } else {
    const char* env = std::getenv("LCM_DEFAULT_URL");
    url = env != nullptr ? std::string(env) : std::string(kProjectLcmUrl);
  }
  // Said once, by the processes that open the bus (the ones that ask for the URL).
  static std::atomic<bool> warned{false};
  const std::string warning = ReceiveBufferWarning(url, KernelReceiveBufferMax());
  if (!warning.empty() && !warned.exchange(true)) {
    std::cerr << g_process_name << ": warning: " << warning << std::endl;
  }
  return url;
}

void InstallShutdownHandlers() {
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool ShutdownRequested() { return g_shutdown.load(); }
void RequestShutdown() { g_shutdown.store(true); }

int64_t NowUtime() { return ClockUtime(CLOCK_REALTIME); }
int64_t MonotonicUtime() { return ClockUtime(CLOCK_MONOTONIC); }

std::string DefaultConfigPath(const std::string& file) {
  const std::string local = "config/" + file;
  if (std::ifstream(local).good()) return local;
#ifdef PBVS_SOURCE_DIR
  const std::string source = std::string(PBVS_SOURCE_DIR) + "/config/" + file;
  if (std::ifstream(source).good()) return source;
#endif
  return local;
}

int RunProcess(const ProcessSpec& spec, int argc, const char* const* argv,
               const std::function<int(const CommandLine&, const std::string&)>& body) {
  std::vector<std::string> value_flags = spec.value_flags;
  value_flags.push_back("config");
  value_flags.push_back("lcm-url");
  std::vector<std::string> switch_flags = spec.switch_flags;
  switch_flags.push_back("help");
  InstallTimedLog();  // every line the process logs carries its time
  g_process_name = spec.name;
  return Guarded(spec.name, spec.usage, [&] {
    const CommandLine cli(argc, argv, value_flags, switch_flags);
    if (cli.Has("help")) {
      std::cout << spec.usage;
      return 0;
    }
    const std::string config_path =
        cli.Get("config", spec.default_config.empty() ? "" : DefaultConfigPath(spec.default_config));
    InstallShutdownHandlers();
    return body(cli, config_path);
  });
}

int RunTool(const ToolSpec& spec, int argc, const char* const* argv,
            const std::function<int(const CommandLine&)>& body) {
  std::vector<std::string> switch_flags = spec.switch_flags;
  switch_flags.push_back("help");
  return Guarded(spec.name, spec.usage, [&] {
    const CommandLine cli(argc, argv, spec.value_flags, switch_flags);
    if (cli.Has("help")) {
      std::cout << spec.usage;
      return 0;
    }
    const size_t count = cli.positional().size();
    if (count < spec.min_positional || count > spec.max_positional) {
      throw CommandLineError("expected " + spec.positional_what + ", received " +
                             std::to_string(count) + (count == 1 ? " argument" : " arguments"));
    }
    return body(cli);
  });
}

}  // namespace pbvs
