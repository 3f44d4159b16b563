#pragma once
// A shell command run as a child in its own process group, its stdout and stderr appended
// to a log file: how pbvs_driver_check runs the driver under test. The group gets the
// signals, so a command that starts helpers (an arm emulator and a driver) stops as one.

#include <optional>
#include <string>

#include <sys/types.h>

namespace pbvs {

struct ChildExit {
  bool clean = false;  // exit code 0
  std::string what;    // "exit code 0", "exit code 3", "killed by signal 9 (Killed)"
};

class ChildProcess {
 public:
  // Starts `/bin/sh -c command`. A command without shell operators is exec'd, so the
  // program is the child itself; in a compound one, `exec` the process whose exit counts
  // ("emulator & exec driver"), or the exit is the shell's.
  // Throws std::runtime_error if the log cannot be opened or fork fails.
  ChildProcess(const std::string& command, const std::string& log_path);
  // Kills what is left of the group (SIGKILL) and reaps the child.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // The child's exit once it happened (reaped); nullopt while it runs.
  std::optional<ChildExit> Poll();
  // Sends sig to the child's whole process group (no-op once the group is gone).
  void SignalGroup(int sig);
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  std::optional<ChildExit> exit_;
};

}  // namespace pbvs
