#pragma once
// Reading an lcm-logger file with every length checked before anything is allocated, for the
// replay and every offline tool. LCM 1.3.1's reader allocates whatever data length an event
// header claims and stops at the first corrupt event as if the log ended there; this one
// refuses events larger than max_event_bytes, skips corrupt bytes to the next event marker,
// and counts what it skipped, so a damaged log loses only the damaged events and says so.
//
// Event layout (big-endian): int32 marker 0xEDA1DA01, int64 event number, int64 timestamp
// (us), int32 channel length (1..LCM_MAX_CHANNEL_NAME_LENGTH), int32 data length, channel,
// data.

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace pbvs {

struct LogRecord {
  int64_t event_number = 0;
  int64_t timestamp = 0;  // us, the logger's receive time
  std::string channel;
  std::vector<uint8_t> data;
};

struct LogReaderCounters {
  int64_t events = 0;           // events read whole
  int64_t corrupt_headers = 0;  // markers followed by an impossible header (skipped)
  int64_t skipped_bytes = 0;    // bytes skipped looking for the next marker
  int64_t oversized = 0;        // events whose data length exceeds max_event_bytes (skipped)
  bool truncated = false;       // the file ends inside an event
};

class LogReader {
 public:
  // Throws std::runtime_error naming the file if it cannot be opened. max_event_bytes > 0.
  explicit LogReader(const std::string& path, int64_t max_event_bytes = int64_t{1} << 26);
  ~LogReader();
  LogReader(const LogReader&) = delete;
  LogReader& operator=(const LogReader&) = delete;

  // The next whole event; false at the end of the file.
  bool Next(LogRecord* record);

  const LogReaderCounters& counters() const { return counters_; }
  // "" for a clean log, else what was skipped, e.g. "2 corrupt event headers, 131 bytes
  // skipped; the file ends inside an event".
  std::string Problems() const;
  const std::string& path() const { return path_; }

 private:
  bool FindMarker();
  bool ReadExactly(void* out, std::size_t bytes);

  std::string path_;
  int64_t max_event_bytes_;
  std::FILE* file_ = nullptr;
  long file_bytes_ = -1;  // at open; -1 if unknown
  LogReaderCounters counters_;
};

// Appends events to an lcm-logger file (the replay's output).
class LogWriter {
 public:
  // Throws std::runtime_error naming the file if it cannot be created.
  explicit LogWriter(const std::string& path);
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  // Throws std::runtime_error if the write fails.
  void Write(const std::string& channel, const uint8_t* data, std::size_t size,
             int64_t timestamp);

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  int64_t next_event_number_ = 0;
};

}  // namespace pbvs
