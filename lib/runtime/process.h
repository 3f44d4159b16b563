#pragma once
// What every pbvs process shares: the standard flags (--help, --config FILE, --lcm-url URL),
// LCM_DEFAULT_URL, SIGINT/SIGTERM handling, the wall clock in utime, and one place that
// turns an exception into a message and a non-zero exit.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "config/command_line.h"

namespace pbvs {

// The LCM URL a process uses: --lcm-url if given, else $LCM_DEFAULT_URL, else the project's
// URL (runtime/lcm_url.h kProjectLcmUrl: LCM's default group with the image receive buffer).
// The first call warns on stderr, naming the sysctl, when the kernel's net.core.rmem_max
// caps the receive buffer the URL asks for (runtime/lcm_url.h ReceiveBufferWarning).
std::string ResolveLcmUrl(const CommandLine& cli);

// Installs handlers so that SIGINT and SIGTERM set a flag instead of killing the process.
void InstallShutdownHandlers();
bool ShutdownRequested();
// For tests and for processes that stop themselves (e.g. after --duration).
void RequestShutdown();

// Microseconds since the Unix epoch (CLOCK_REALTIME), the bus's utime.
int64_t NowUtime();
// Microseconds of CLOCK_MONOTONIC, for rates and timeouts that must not jump.
int64_t MonotonicUtime();

struct ProcessSpec {
  std::string name;                         // e.g. "pbvs_robot_sim"
  std::string usage;                        // the --help text
  std::vector<std::string> value_flags;     // besides config and lcm-url
  std::vector<std::string> switch_flags;    // besides help
  std::string default_config = "";          // relative to the source tree's config/, e.g. "robot_sim.yaml"
};

// Times every line written to std::cerr (runtime/timed_log.h), parses the command line
// (adding the standard flags), prints --help, and runs body(cli, config_path) inside a try
// block: any exception is printed as "<name>: <what>" and the process exits 1; a
// command-line error exits 2 with the usage.
int RunProcess(const ProcessSpec& spec, int argc, const char* const* argv,
               const std::function<int(const CommandLine&, const std::string&)>& body);

// An offline tool: reads logs or files, never the bus. Besides its own flags it takes --help,
// and `min_positional` to `max_positional` positional arguments (what they are, for the
// error: "one log file", "two logs").
struct ToolSpec {
  std::string name;
  std::string usage;
  std::vector<std::string> value_flags;
  std::vector<std::string> switch_flags;  // besides help
  size_t min_positional = 0;
  size_t max_positional = 0;
  std::string positional_what;
};
inline constexpr size_t kAnyCount = static_cast<size_t>(-1);

// Parses the command line, prints --help, checks the positional count and runs body(cli),
// with the exits of RunProcess: 2 with the usage for a command-line error (a wrong count is
// one), 1 with "<name>: <what>" for any other exception.
int RunTool(const ToolSpec& spec, int argc, const char* const* argv,
            const std::function<int(const CommandLine&)>& body);

// The default config file of a process: config/<file> under the working directory if it
// exists, else under the source tree the binary was built from.
std::string DefaultConfigPath(const std::string& file);

}  // namespace pbvs
