#include "bus/log_reader.h"

#include <cerrno>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace pbvs {
namespace {

constexpr uint32_t kMarker = 0xEDA1DA01u;
constexpr int32_t kMaxChannelBytes = 63;  // LCM_MAX_CHANNEL_NAME_LENGTH

uint64_t BigEndian(const uint8_t* p, int bytes) {
  uint64_t value = 0;
  for (int i = 0; i < bytes; ++i) value = (value << 8) | p[i];
  return value;
}

void PutBigEndian(uint64_t value, int bytes, std::vector<uint8_t>* out) {
  for (int i = bytes - 1; i >= 0; --i) out->push_back(static_cast<uint8_t>(value >> (8 * i)));
}

}  // namespace

LogReader::LogReader(const std::string& path, int64_t max_event_bytes)
    : path_(path), max_event_bytes_(max_event_bytes) {
  if (max_event_bytes_ <= 0) {
    throw std::invalid_argument("LogReader: max_event_bytes: expected > 0, received " +
                                std::to_string(max_event_bytes_));
  }
  file_ = std::fopen(path.c_str(), "rb");
  if (file_ == nullptr) {
    throw std::runtime_error("cannot open LCM log '" + path + "' (" + std::strerror(errno) +
                             "): expected a file written by lcm-logger");
  }
  // The size at open: a log still being written is read as far as it was then.
  if (std::fseek(file_, 0, SEEK_END) == 0) file_bytes_ = std::ftell(file_);
  std::fseek(file_, 0, SEEK_SET);
}

LogReader::~LogReader() {
  if (file_ != nullptr) std::fclose(file_);
}

bool LogReader::ReadExactly(void* out, std::size_t bytes) {
  return std::fread(out, 1, bytes, file_) == bytes;
}

bool LogReader::FindMarker() {
  uint32_t window = 0;
  int have = 0;
  int64_t scanned = 0;
  for (int c = std::fgetc(file_); c != EOF; c = std::fgetc(file_)) {
    window = (window << 8) | static_cast<uint32_t>(c);
    ++scanned;
    if (++have >= 4 && window == kMarker) {
      counters_.skipped_bytes += scanned - 4;
      return true;
    }
  }
  counters_.skipped_bytes += scanned;
  return false;
}

bool LogReader::Next(LogRecord* record) {
  while (FindMarker()) {
    uint8_t header[8 + 8 + 4 + 4];
    if (!ReadExactly(header, sizeof(header))) {
      counters_.truncated = true;
      return false;
    }
    const long after_marker = std::ftell(file_) - static_cast<long>(sizeof(header));
    const int64_t event_number = static_cast<int64_t>(BigEndian(header, 8));
    const int64_t timestamp = static_cast<int64_t>(BigEndian(header + 8, 8));
    const int32_t channel_bytes = static_cast<int32_t>(BigEndian(header + 16, 4));
    const int32_t data_bytes = static_cast<int32_t>(BigEndian(header + 20, 4));
    if (channel_bytes < 1 || channel_bytes > kMaxChannelBytes || data_bytes < 0) {
      ++counters_.corrupt_headers;
      std::fseek(file_, after_marker, SEEK_SET);  // resume the search inside this header
      continue;
    }
    if (data_bytes > max_event_bytes_) {
      ++counters_.oversized;
      std::fseek(file_, after_marker, SEEK_SET);
      continue;
    }
    record->channel.assign(static_cast<std::size_t>(channel_bytes), '\0');
    if (!ReadExactly(record->channel.data(), record->channel.size())) {
      counters_.truncated = true;
      return false;
    }
    // Bounded by max_event_bytes, and never more than the file still holds: a data length
    // beyond the end is a truncated last event, found without allocating it.
    const long here = std::ftell(file_);
    if (file_bytes_ >= 0 && here >= 0 && data_bytes > file_bytes_ - here) {
      counters_.truncated = true;
      return false;
    }
    record->data.resize(static_cast<std::size_t>(data_bytes));
    if (data_bytes > 0 && !ReadExactly(record->data.data(), record->data.size())) {
      counters_.truncated = true;
      return false;
    }
    record->event_number = event_number;
    record->timestamp = timestamp;
    ++counters_.events;
    return true;
  }
  return false;
}

std::string LogReader::Problems() const {
  std::ostringstream out;
  const LogReaderCounters& c = counters_;
  auto add = [&](int64_t n, const char* what) {
    if (n == 0) return;
    if (out.tellp() > 0) out << ", ";
    out << n << " " << what;
  };
  add(c.corrupt_headers, "corrupt event headers");
  add(c.oversized, "oversized events");
  add(c.skipped_bytes, "bytes skipped");
  if (c.truncated) out << (out.tellp() > 0 ? "; " : "") << "the file ends inside an event";
  return out.str();
}

LogWriter::LogWriter(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    throw std::runtime_error("cannot create the log '" + path + "' (" + std::strerror(errno) +
                             ")");
  }
}

LogWriter::~LogWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void LogWriter::Write(const std::string& channel, const uint8_t* data, std::size_t size,
                      int64_t timestamp) {
  if (channel.empty() || channel.size() > static_cast<std::size_t>(kMaxChannelBytes) ||
      size > static_cast<std::size_t>(INT32_MAX)) {
    throw std::runtime_error("log '" + path_ + "': cannot write an event on channel '" +
                             channel + "' of " + std::to_string(size) + " bytes");
  }
  std::vector<uint8_t> header;
  PutBigEndian(kMarker, 4, &header);
  PutBigEndian(static_cast<uint64_t>(next_event_number_++), 8, &header);
  PutBigEndian(static_cast<uint64_t>(timestamp), 8, &header);
  PutBigEndian(channel.size(), 4, &header);
  PutBigEndian(size, 4, &header);
  if (std::fwrite(header.data(), 1, header.size(), file_) != header.size() ||
      std::fwrite(channel.data(), 1, channel.size(), file_) != channel.size() ||
      (size > 0 && std::fwrite(data, 1, size, file_) != size)) {
    throw std::runtime_error("cannot write to the log '" + path_ + "'");
  }
}

}  // namespace pbvs
