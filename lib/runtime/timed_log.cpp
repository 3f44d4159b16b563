#include "runtime/timed_log.h"

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <limits>

#include "runtime/process.h"

namespace pbvs {

std::string LogLinePrefix(int64_t now_utime, int64_t start_utime) {
  const double t = static_cast<double>(now_utime - start_utime) * 1e-6;
  const time_t seconds = static_cast<time_t>(now_utime / 1000000);
  const int ms = static_cast<int>((now_utime % 1000000) / 1000);
  tm local{};
  localtime_r(&seconds, &local);
  char text[64];
  std::snprintf(text, sizeof(text), "[t+%8.3f %02d:%02d:%02d.%03d] ", t, local.tm_hour,
                local.tm_min, local.tm_sec, ms);
  return text;
}

bool IsTimedLine(const std::string& line) {
  // "[t+" then the 8-wide seconds, a space and HH:MM:SS.mmm, then "] ".
  constexpr size_t kPrefixSize = 26;
  return line.size() >= kPrefixSize && line.compare(0, 3, "[t+") == 0 && line[11] == ' ' &&
         line[14] == ':' && line[17] == ':' && line[20] == '.' && line[24] == ']';
}

std::optional<int64_t> ParseRunStart(const char* text) {
  if (text == nullptr || *text == '\0') return std::nullopt;
  int64_t value = 0;
  for (const char* c = text; *c != '\0'; ++c) {
    if (*c < '0' || *c > '9') return std::nullopt;
    if (value > (std::numeric_limits<int64_t>::max() - (*c - '0')) / 10) return std::nullopt;
    value = value * 10 + (*c - '0');
  }
  if (value <= 0) return std::nullopt;
  return value;
}

TimedLineBuffer::TimedLineBuffer(std::streambuf* sink, int64_t start_utime, Clock now_utime)
    : sink_(sink), start_utime_(start_utime), now_utime_(std::move(now_utime)) {}

bool TimedLineBuffer::PutLocked(char c) {
  if (at_line_start_) {
    const std::string prefix = LogLinePrefix(now_utime_(), start_utime_);
    const auto size = static_cast<std::streamsize>(prefix.size());
    if (sink_->sputn(prefix.data(), size) != size) return false;
    at_line_start_ = false;
  }
  if (sink_->sputc(c) == traits_type::eof()) return false;
  if (c == '\n') at_line_start_ = true;
  return true;
}

int TimedLineBuffer::overflow(int c) {
  if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
  std::lock_guard<std::mutex> lock(mutex_);
  return PutLocked(traits_type::to_char_type(c)) ? c : traits_type::eof();
}

std::streamsize TimedLineBuffer::xsputn(const char* text, std::streamsize count) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::streamsize written = 0;
  while (written < count && PutLocked(text[written])) ++written;
  return written;
}

int TimedLineBuffer::sync() {
  std::lock_guard<std::mutex> lock(mutex_);
  return sink_->pubsync();
}

int64_t RunStartUtime() {
  return ParseRunStart(std::getenv(kRunStartEnv)).value_or(NowUtime());
}

void InstallTimedLog() {
  static TimedLineBuffer* installed = nullptr;
  if (installed != nullptr) return;
  const int64_t start = RunStartUtime();
  // Never freed: std::cerr may be written to until the very end of the process.
  installed = new TimedLineBuffer(std::cerr.rdbuf(), start, NowUtime);
  std::cerr.rdbuf(installed);
}

}  // namespace pbvs
