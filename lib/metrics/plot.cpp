#include "metrics/plot.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <vector>

extern char** environ;

namespace pbvs {
namespace {

// Exit statuses of tools/pbvs_plot.py.
constexpr int kScriptMissingMatplotlib = 3;
constexpr size_t kMaxCapturedOutput = 16 * 1024;

bool IsFile(const std::string& path) {
  struct stat s;
  return ::stat(path.c_str(), &s) == 0 && S_ISREG(s.st_mode);
}

// The first "plots skipped" message of the process goes to stderr; later ones are dropped.
void SayOnce(const std::string& message) {
  static std::atomic<bool> said{false};
  if (!said.exchange(true)) std::cerr << message << std::endl;
}

// PBVS_PLOT if set, else `pbvs_plot` beside the running executable; "" and `missing` set if
// neither is a file.
std::string FindScript(std::string* missing) {
  const char* env = std::getenv("PBVS_PLOT");
  if (env != nullptr && *env != '\0') {
    if (IsFile(env)) return env;
    *missing = std::string("pbvs_plot: PBVS_PLOT=") + env + " names no file; plots skipped";
    return "";
  }
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  const std::string script = error ? "pbvs_plot" : (exe.parent_path() / "pbvs_plot").string();
  if (!error && IsFile(script)) return script;
  *missing = "pbvs_plot: no plot script at " + script +
             " (the build copies tools/pbvs_plot.py there; or set PBVS_PLOT to it); plots skipped";
  return "";
}

// Debian's python3 (whose dist-packages hold python3-matplotlib), else python3 on PATH.
std::string FindPython() {
  if (::access("/usr/bin/python3", X_OK) == 0) return "/usr/bin/python3";
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path == nullptr ? "" : path);
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/python3";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

struct RunResult {
  bool exited = false;  // else killed by a signal (`code` is then the signal)
  int code = 0;
  std::string output;  // stdout and stderr, the first kMaxCapturedOutput bytes
};

// Runs python with the script and the spec (no shell), stdin from /dev/null, and waits.
RunResult Run(const std::string& python, const std::string& script, const std::string& spec) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("pbvs_plot: cannot make a pipe: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 2);
  std::vector<char*> argv = {const_cast<char*>(python.c_str()),
                             const_cast<char*>(script.c_str()),
                             const_cast<char*>(spec.c_str()), nullptr};
  pid_t pid = -1;
  const int spawned = ::posix_spawn(&pid, python.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (spawned != 0) {
    ::close(fds[0]);
    throw std::runtime_error("pbvs_plot: cannot run " + python + " " + script + ": " +
                             std::strerror(spawned));
  }
  RunResult result;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fds[0], buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    const size_t room = kMaxCapturedOutput - std::min(kMaxCapturedOutput, result.output.size());
    result.output.append(buffer, std::min(room, static_cast<size_t>(n)));
  }
  ::close(fds[0]);
  int status = 0;
  pid_t waited;
  do {
    waited = ::waitpid(pid, &status, 0);
  } while (waited < 0 && errno == EINTR);
  if (waited < 0) {
    // SIGCHLD ignored: the child was reaped without its status.
    throw std::runtime_error("pbvs_plot: cannot wait for " + script + ": " + std::strerror(errno));
  }
  result.exited = WIFEXITED(status);
  result.code = result.exited ? WEXITSTATUS(status) : WTERMSIG(status);
  return result;
}

std::string Trimmed(std::string text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  return text;
}

// JSON text for the spec. JSON has no NaN or infinity: callers pass finite numbers only.
std::string Quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char escaped[8];
          std::snprintf(escaped, sizeof(escaped), "\\u%04x", static_cast<unsigned char>(c));
          out += escaped;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.9g", value);
  return text;
}

std::string NumberList(const std::vector<double>& values) {
  std::string out = "[";
  for (size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ",";
    out += Number(values[i]);
  }
  return out + "]";
}

// The spec file next to the PNG, removed when this goes out of scope.
class SpecFile {
 public:
  SpecFile(const std::string& png, const std::string& json) : path_(png + ".plot.json") {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out << json;
    out.close();
    if (!out) {
      Remove();
      throw std::runtime_error("cannot write plot '" + png + "': cannot write its spec '" + path_ +
                               "'");
    }
  }
  ~SpecFile() { Remove(); }
  SpecFile(const SpecFile&) = delete;
  SpecFile& operator=(const SpecFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  void Remove() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  std::string path_;
};

// Writes the spec, runs the script over it; see plot.h for what it returns and throws.
bool Draw(const std::string& json, const std::string& png) {
  const SpecFile spec(png, json);
  std::string missing;
  const std::string script = FindScript(&missing);
  if (script.empty()) {
    SayOnce(missing);
    return false;
  }
  const std::string python = FindPython();
  if (python.empty()) {
    SayOnce("pbvs_plot: python3 is not installed (apt-get install python3 python3-matplotlib); "
            "plots skipped");
    return false;
  }
  const RunResult run = Run(python, script, spec.path());
  if (run.exited && run.code == 0) return true;
  if (run.exited && run.code == kScriptMissingMatplotlib) {
    SayOnce(Trimmed(run.output).empty()
                ? "pbvs_plot: python3-matplotlib is not installed (apt-get install "
                  "python3-matplotlib); plots skipped"
                : Trimmed(run.output));
    return false;
  }
  throw std::runtime_error("cannot write plot '" + png + "': " + python + " " + script + " " +
                           (run.exited ? "exited " : "was killed by signal ") +
                           std::to_string(run.code) +
                           (Trimmed(run.output).empty() ? "" : ": " + Trimmed(run.output)));
}

std::string Header(const char* kind, const std::string& title, const std::string& x_label,
                   const std::string& y_label, bool log_y, const std::string& path) {
  return std::string("{\"kind\":\"") + kind + "\",\"title\":" + Quoted(title) +
         ",\"x_label\":" + Quoted(x_label) + ",\"y_label\":" + Quoted(y_label) +
         ",\"log_y\":" + (log_y ? "true" : "false") + ",\"out\":" + Quoted(path);
}

}  // namespace

bool WriteLinePlot(const LinePlot& plot, const std::string& path) {
  std::string json = Header("lines", plot.title, plot.x_label, plot.y_label, plot.log_y, path);
  json += ",\"series\":[";
  for (size_t k = 0; k < plot.series.size(); ++k) {
    const PlotSeries& s = plot.series[k];
    std::vector<double> x, y;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (plot.log_y && s.y[i] <= 0.0)) {
        continue;
      }
      x.push_back(s.x[i]);
      y.push_back(s.y[i]);
    }
    if (k > 0) json += ",";
    json += "{\"name\":" + Quoted(s.name) + ",\"x\":" + NumberList(x) + ",\"y\":" + NumberList(y) +
            "}";
  }
  json += "]}\n";
  return Draw(json, path);
}

bool WriteHistogram(const std::vector<double>& values, int bins, const std::string& title,
                    const std::string& x_label, const std::string& path) {
  std::vector<double> finite;
  for (const double v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  std::string json = Header("histogram", title, x_label, "count", false, path);
  json += ",\"bins\":" + std::to_string(std::max(1, bins)) + ",\"values\":" + NumberList(finite) +
          "}\n";
  return Draw(json, path);
}

}  // namespace pbvs
