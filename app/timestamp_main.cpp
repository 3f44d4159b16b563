// pbvs_timestamp: the time prefix of every pbvs log line (runtime/timed_log.h) for a program
// that is not ours. sim/launch.sh pipes lcm-logger's and a hardware driver's output through
// it, so every log of a run is timed the same way.
//   some_driver 2>&1 | pbvs_timestamp > driver.log
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <string>

#include "runtime/process.h"
#include "runtime/timed_log.h"

int main(int argc, char** argv) {
  const pbvs::ToolSpec spec{
      "pbvs_timestamp",
      "usage: pbvs_timestamp < INPUT > OUTPUT\n"
      "  Copies standard input to standard output, each line prefixed with\n"
      "  \"[t+SECONDS HH:MM:SS.mmm] \": the bus time since $PBVS_RUN_START_UTIME (else since\n"
      "  this tool started) and the local wall time when the line arrives; a line that\n"
      "  already carries the prefix (a pbvs process) passes unchanged. Each line is\n"
      "  flushed as it ends.\n",
      {}, {}, 0, 0, "no arguments"};
  return pbvs::RunTool(spec, argc, argv, [](const pbvs::CommandLine&) {
    // It ends when its input does: a Ctrl-C that reaches the whole process group must not
    // take it before the process it times has written its last lines.
    std::signal(SIGINT, SIG_IGN);
    std::signal(SIGTERM, SIG_IGN);
    const int64_t start = pbvs::RunStartUtime();
    // Whole lines, flushed one by one; a line a pbvs process already timed (a driver that is
    // one of ours, run through bash -c) passes as it is.
    for (std::string line; std::getline(std::cin, line);) {
      if (!pbvs::IsTimedLine(line)) std::cout << pbvs::LogLinePrefix(pbvs::NowUtime(), start);
      std::cout << line << (std::cin.eof() ? "" : "\n") << std::flush;
    }
    return 0;
  });
}
