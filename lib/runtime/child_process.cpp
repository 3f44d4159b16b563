#include "runtime/child_process.h"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace pbvs {
namespace {

// A command without shell operators is one program: exec'd, so that program is the child
// whose exit counts, not a shell killed by the group's SIGINT while it waited (dash does not
// exec a lone command itself).
std::string ShellCommand(const std::string& command) {
  if (command.find_first_of(";&|()`\n") != std::string::npos ||
      command.rfind("exec ", 0) == 0) {
    return command;
  }
  return "exec " + command;
}

}  // namespace

ChildProcess::ChildProcess(const std::string& command, const std::string& log_path) {
  const int log = open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log < 0) {
    throw std::runtime_error("cannot open the log '" + log_path + "': " + std::strerror(errno));
  }
  const std::string shell_command = ShellCommand(command);
  pid_ = fork();
  if (pid_ < 0) {
    const int error = errno;
    close(log);
    throw std::runtime_error(std::string("fork failed: ") + std::strerror(error));
  }
  if (pid_ == 0) {
    // The child: its own group, output to the log, default signal dispositions.
    setpgid(0, 0);
    dup2(log, STDOUT_FILENO);
    dup2(log, STDERR_FILENO);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    execl("/bin/sh", "sh", "-c", shell_command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Also from the parent, so the group exists before the first SignalGroup (no race).
  setpgid(pid_, pid_);
  close(log);
}

ChildProcess::~ChildProcess() {
  SignalGroup(SIGKILL);
  if (!exit_ && pid_ > 0) waitpid(pid_, nullptr, 0);
}

std::optional<ChildExit> ChildProcess::Poll() {
  if (exit_ || pid_ <= 0) return exit_;
  int status = 0;
  const pid_t done = waitpid(pid_, &status, WNOHANG);
  if (done != pid_) return std::nullopt;
  ChildExit result;
  if (WIFEXITED(status)) {
    result.clean = WEXITSTATUS(status) == 0;
    result.what = "exit code " + std::to_string(WEXITSTATUS(status));
  } else if (WIFSIGNALED(status)) {
    result.what = "killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
                  strsignal(WTERMSIG(status)) + ")";
  } else {
    result.what = "ended with status " + std::to_string(status);
  }
  exit_ = result;
  return exit_;
}

void ChildProcess::SignalGroup(int sig) {
  if (pid_ > 0) kill(-pid_, sig);  // ESRCH once the group is gone: nothing to do
}

}  // namespace pbvs
