#include "bus/log_reader.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "test_support/allocation_guard.h"
#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;
using test::TempDir;

struct Event {
  std::string channel;
  std::vector<uint8_t> data;
  int64_t timestamp = 0;
};

std::vector<Event> SomeEvents() {
  std::vector<Event> events;
  events.push_back({"ROBOT_STATUS", {1, 2, 3, 4, 5}, 1'000});
  events.push_back({"IMAGE_FEATURES", {}, 2'000});  // an empty payload
  events.push_back({std::string(63, 'C'), std::vector<uint8_t>(300, 0xAB), 3'000});
  // A payload holding the event marker: data, not a new event.
  events.push_back({"TARGET_POSE", {0xED, 0xA1, 0xDA, 0x01, 0, 0, 0, 0}, 4'000});
  events.push_back({"X", {9}, -5});
  return events;
}

std::vector<uint8_t> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void WriteBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

std::string WriteLog(const TempDir& dir, const std::string& name, const std::vector<Event>& events) {
  const std::string path = (dir.path() / name).string();
  LogWriter writer(path);
  for (const Event& e : events) writer.Write(e.channel, e.data.data(), e.data.size(), e.timestamp);
  return path;
}

// One event's bytes as lcm-logger writes them.
std::vector<uint8_t> EventBytes(int64_t number, int64_t timestamp, const std::string& channel,
                                const std::vector<uint8_t>& data) {
  std::vector<uint8_t> out;
  auto put = [&](uint64_t value, int bytes) {
    for (int i = bytes - 1; i >= 0; --i) out.push_back(static_cast<uint8_t>(value >> (8 * i)));
  };
  put(0xEDA1DA01u, 4);
  put(static_cast<uint64_t>(number), 8);
  put(static_cast<uint64_t>(timestamp), 8);
  put(channel.size(), 4);
  put(data.size(), 4);
  out.insert(out.end(), channel.begin(), channel.end());
  out.insert(out.end(), data.begin(), data.end());
  return out;
}

// A header claiming channel_bytes and data_bytes (as int32), with no payload after it.
std::vector<uint8_t> Header(int64_t number, int32_t channel_bytes, int32_t data_bytes) {
  std::vector<uint8_t> out = EventBytes(number, 0, "", {});
  for (int i = 0; i < 4; ++i) {
    out[20 + i] = static_cast<uint8_t>(static_cast<uint32_t>(channel_bytes) >> (24 - 8 * i));
    out[24 + i] = static_cast<uint8_t>(static_cast<uint32_t>(data_bytes) >> (24 - 8 * i));
  }
  return out;
}

void Append(std::vector<uint8_t>* to, const std::vector<uint8_t>& bytes) {
  to->insert(to->end(), bytes.begin(), bytes.end());
}

std::vector<LogRecord> ReadAll(LogReader* reader) {
  std::vector<LogRecord> records;
  LogRecord record;
  while (reader->Next(&record)) records.push_back(record);
  return records;
}

void ExpectSameEvent(const LogRecord& record, const Event& event) {
  EXPECT_EQ(record.channel, event.channel);
  EXPECT_EQ(record.data, event.data);
  EXPECT_EQ(record.timestamp, event.timestamp);
}

TEST(LogReaderTest, ReadsBackWhatLogWriterWroteEventForEvent) {
  TempDir dir;
  const std::vector<Event> events = SomeEvents();
  const std::string path = WriteLog(dir, "clean.lcmlog", events);
  LogReader reader(path);
  EXPECT_EQ(reader.path(), path);
  const std::vector<LogRecord> records = ReadAll(&reader);
  ASSERT_EQ(records.size(), events.size());
  for (std::size_t i = 0; i < events.size(); ++i) {
    SCOPED_TRACE(i);
    ExpectSameEvent(records[i], events[i]);
    EXPECT_EQ(records[i].event_number, static_cast<int64_t>(i));
  }
  EXPECT_EQ(reader.counters().events, static_cast<int64_t>(events.size()));
  EXPECT_EQ(reader.counters().corrupt_headers, 0);
  EXPECT_EQ(reader.counters().skipped_bytes, 0);
  EXPECT_EQ(reader.counters().oversized, 0);
  EXPECT_FALSE(reader.counters().truncated);
  EXPECT_EQ(reader.Problems(), "");
  LogRecord more;
  EXPECT_FALSE(reader.Next(&more));  // and stays at the end
}

TEST(LogReaderTest, EmptyFileHasNoEventsAndNoProblems) {
  TempDir dir;
  const std::string path = WriteLog(dir, "empty.lcmlog", {});
  LogReader reader(path);
  EXPECT_TRUE(ReadAll(&reader).empty());
  EXPECT_EQ(reader.Problems(), "");
}

TEST(LogReaderTest, SameFormatAsLcmsOwnLogFile) {
  TempDir dir;
  const std::vector<Event> events = SomeEvents();
  // Ours read by LCM.
  {
    const std::string path = WriteLog(dir, "ours.lcmlog", events);
    lcm::LogFile log(path, "r");
    ASSERT_TRUE(log.good());
    for (const Event& e : events) {
      const lcm::LogEvent* event = log.readNextEvent();
      ASSERT_NE(event, nullptr);
      EXPECT_EQ(event->channel, e.channel);
      EXPECT_EQ(event->timestamp, e.timestamp);
      ASSERT_EQ(event->datalen, static_cast<int32_t>(e.data.size()));
      const auto* data = static_cast<const uint8_t*>(event->data);
      EXPECT_EQ(std::vector<uint8_t>(data, data + event->datalen), e.data);
    }
    EXPECT_EQ(log.readNextEvent(), nullptr);
  }
  // LCM's read by ours.
  {
    const std::string path = (dir.path() / "lcm.lcmlog").string();
    {
      lcm::LogFile log(path, "w");
      ASSERT_TRUE(log.good());
      for (const Event& e : events) {
        lcm::LogEvent event{};
        event.timestamp = e.timestamp;
        event.channel = e.channel;
        event.datalen = static_cast<int32_t>(e.data.size());
        std::vector<uint8_t> data = e.data;
        event.data = data.data();
        ASSERT_EQ(log.writeEvent(&event), 0);
      }
    }
    LogReader reader(path);
    const std::vector<LogRecord> records = ReadAll(&reader);
    ASSERT_EQ(records.size(), events.size());
    for (std::size_t i = 0; i < events.size(); ++i) ExpectSameEvent(records[i], events[i]);
    EXPECT_EQ(reader.Problems(), "");
  }
}

TEST(LogReaderTest, GarbageBetweenEventsIsSkippedAndCounted) {
  TempDir dir;
  std::vector<uint8_t> bytes;
  Append(&bytes, {0x11, 0x22, 0x33});  // before the first event
  Append(&bytes, EventBytes(0, 10, "A", {1}));
  Append(&bytes, {0xED, 0xA1, 0xDA, 0x00, 0x01, 0x02, 0x03});  // almost a marker
  Append(&bytes, EventBytes(1, 20, "B", {2, 2}));
  Append(&bytes, {0xEE});  // after the last
  const std::string path = (dir.path() / "garbage.lcmlog").string();
  WriteBytes(path, bytes);
  LogReader reader(path);
  const std::vector<LogRecord> records = ReadAll(&reader);
  ASSERT_EQ(records.size(), 2u);
  ExpectSameEvent(records[0], {"A", {1}, 10});
  ExpectSameEvent(records[1], {"B", {2, 2}, 20});
  EXPECT_EQ(reader.counters().skipped_bytes, 3 + 7 + 1);
  EXPECT_EQ(reader.counters().corrupt_headers, 0);
  EXPECT_FALSE(reader.counters().truncated);
  EXPECT_EQ(reader.Problems(), "11 bytes skipped");
}

TEST(LogReaderTest, CorruptHeadersAreSkippedAndTheNextEventFound) {
  TempDir dir;
  std::vector<uint8_t> bytes;
  Append(&bytes, EventBytes(0, 10, "A", {1}));
  Append(&bytes, Header(1, 0, 5));       // channel length 0
  Append(&bytes, EventBytes(2, 20, "B", {2}));
  Append(&bytes, Header(3, 64, 5));      // channel length beyond LCM's 63
  Append(&bytes, Header(4, -1, 5));      // negative channel length
  Append(&bytes, Header(5, 1, -1));      // negative data length
  Append(&bytes, EventBytes(6, 30, "C", {3}));
  const std::string path = (dir.path() / "corrupt.lcmlog").string();
  WriteBytes(path, bytes);
  LogReader reader(path);
  const std::vector<LogRecord> records = ReadAll(&reader);
  ASSERT_EQ(records.size(), 3u);
  ExpectSameEvent(records[0], {"A", {1}, 10});
  ExpectSameEvent(records[1], {"B", {2}, 20});
  ExpectSameEvent(records[2], {"C", {3}, 30});
  EXPECT_EQ(records[2].event_number, 6);
  EXPECT_EQ(reader.counters().corrupt_headers, 4);
  // The search resumes right after each bad marker: its 24 header bytes are skipped.
  EXPECT_EQ(reader.counters().skipped_bytes, 4 * 24);
  EXPECT_EQ(reader.Problems(), "4 corrupt event headers, 96 bytes skipped");
}

TEST(LogReaderTest, AnEventStartingInsideABrokenHeaderIsStillFound) {
  // A marker and 10 bytes of a cut-off event, then a whole event: the broken header's 24
  // bytes reach into the good event, so the search must resume inside them.
  TempDir dir;
  std::vector<uint8_t> bytes = EventBytes(0, 0, "A", {1});
  bytes.resize(4 + 10);
  Append(&bytes, EventBytes(1, 20, "B", {2}));
  const std::string path = (dir.path() / "cut.lcmlog").string();
  WriteBytes(path, bytes);
  LogReader reader(path);
  const std::vector<LogRecord> records = ReadAll(&reader);
  ASSERT_EQ(records.size(), 1u);
  ExpectSameEvent(records[0], {"B", {2}, 20});
  EXPECT_EQ(reader.counters().corrupt_headers, 1);
  EXPECT_EQ(reader.counters().skipped_bytes, 10);
}

TEST(LogReaderTest, OversizedEventsAreSkippedWithoutAllocatingThem) {
  TempDir dir;
  std::vector<uint8_t> bytes;
  Append(&bytes, EventBytes(0, 10, "A", {1}));
  Append(&bytes, EventBytes(1, 20, "BIG", std::vector<uint8_t>(2000, 0x55)));  // > 1024
  Append(&bytes, EventBytes(2, 30, "C", {3}));
  const std::string path = (dir.path() / "big.lcmlog").string();
  WriteBytes(path, bytes);
  LogReader reader(path, 1024);
  const std::vector<LogRecord> records = ReadAll(&reader);
  ASSERT_EQ(records.size(), 2u);
  ExpectSameEvent(records[0], {"A", {1}, 10});
  ExpectSameEvent(records[1], {"C", {3}, 30});
  EXPECT_EQ(reader.counters().oversized, 1);
  EXPECT_EQ(reader.counters().skipped_bytes, 24 + 3 + 2000);
  EXPECT_EQ(reader.Problems(), "1 oversized events, 2027 bytes skipped");
}

TEST(LogReaderTest, AHugeDeclaredLengthIsNeverAllocated) {
  TempDir dir;
  std::vector<uint8_t> bytes;
  Append(&bytes, EventBytes(0, 10, "A", {1}));
  Append(&bytes, Header(1, 1, INT32_MAX));  // 2 GB claimed, none there
  bytes.push_back('Z');
  Append(&bytes, EventBytes(2, 30, "C", {3}));
  const std::string path = (dir.path() / "huge.lcmlog").string();
  WriteBytes(path, bytes);
  test::AllocationGuard guard;  // the default limit: 64 MiB per event
  LogReader reader(path);
  const std::vector<LogRecord> records = ReadAll(&reader);
  EXPECT_EQ(guard.refused(), 0) << "asked for " << guard.largest() << " bytes";
  ASSERT_EQ(records.size(), 2u);
  ExpectSameEvent(records[1], {"C", {3}, 30});
  EXPECT_EQ(reader.counters().oversized, 1);
}

TEST(LogReaderTest, ATruncatedLastEventIsReportedAndTheRestRead) {
  TempDir dir;
  const std::vector<Event> events = SomeEvents();
  const std::vector<uint8_t> whole = ReadBytes(WriteLog(dir, "whole.lcmlog", events));
  // Where each event ends.
  std::vector<std::size_t> ends;
  std::size_t end = 0;
  for (const Event& e : events) {
    end += 4 + 8 + 8 + 4 + 4 + e.channel.size() + e.data.size();
    ends.push_back(end);
  }
  ASSERT_EQ(ends.back(), whole.size());
  const std::string path = (dir.path() / "cut.lcmlog").string();
  for (std::size_t size = 0; size < whole.size(); ++size) {
    SCOPED_TRACE("cut at " + std::to_string(size));
    WriteBytes(path, std::vector<uint8_t>(whole.begin(), whole.begin() + size));
    LogReader reader(path);
    const std::vector<LogRecord> records = ReadAll(&reader);
    std::size_t complete = 0;
    while (complete < ends.size() && ends[complete] <= size) ++complete;
    ASSERT_EQ(records.size(), complete);
    for (std::size_t i = 0; i < complete; ++i) ExpectSameEvent(records[i], events[i]);
    const bool at_boundary = size == 0 || (complete > 0 && ends[complete - 1] == size);
    EXPECT_EQ(reader.Problems().empty(), at_boundary) << reader.Problems();
    const std::size_t start = complete == 0 ? 0 : ends[complete - 1];
    if (size - start >= 4) {
      // The marker of the cut event is there: the file ends inside an event.
      EXPECT_TRUE(reader.counters().truncated);
      EXPECT_TRUE(Contains(reader.Problems(), "the file ends inside an event"));
    } else {
      // Part of a marker only: bytes skipped looking for one.
      EXPECT_EQ(reader.counters().skipped_bytes, static_cast<int64_t>(size - start));
    }
    if (HasFailure()) break;
  }
}

TEST(LogReaderTest, RandomDamageNeverCrashesNorAllocatesBeyondTheLimit) {
  TempDir dir;
  std::vector<Event> events;
  std::vector<std::size_t> ends;
  std::size_t end = 0;
  for (int i = 0; i < 40; ++i) {
    events.push_back({"CHANNEL_" + std::to_string(i % 5),
                      std::vector<uint8_t>(static_cast<std::size_t>(10 + 7 * i), static_cast<uint8_t>(i)),
                      1000 * i});
    end += 28 + events.back().channel.size() + events.back().data.size();
    ends.push_back(end);
  }
  const std::vector<uint8_t> whole = ReadBytes(WriteLog(dir, "whole.lcmlog", events));
  ASSERT_EQ(whole.size(), end);
  const std::string path = (dir.path() / "damaged.lcmlog").string();
  std::mt19937 random(1234);
  for (int trial = 0; trial < 300; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    std::vector<uint8_t> damaged = whole;
    std::size_t first_damage = damaged.size();
    const int flips = 1 + static_cast<int>(random() % 16);
    for (int i = 0; i < flips; ++i) {
      const std::size_t at = random() % damaged.size();
      damaged[at] = static_cast<uint8_t>(damaged[at] ^ (1 + random() % 255));
      first_damage = std::min(first_damage, at);
    }
    if (trial % 3 == 0) damaged.resize(random() % damaged.size());  // cut short as well
    WriteBytes(path, damaged);
    test::AllocationGuard guard(std::size_t{1} << 20);
    LogReader reader(path, 4096);
    const std::vector<LogRecord> records = ReadAll(&reader);
    EXPECT_EQ(guard.refused(), 0);
    EXPECT_EQ(reader.counters().events, static_cast<int64_t>(records.size()));
    // Only the logged events' markers are in the file (no payload byte here is 0xED), so
    // damage can lose events but never invent more.
    EXPECT_LE(records.size(), events.size());
    // Every event before the first damaged byte is read as it was written.
    std::size_t intact = 0;
    while (intact < ends.size() && ends[intact] <= std::min(first_damage, damaged.size())) ++intact;
    ASSERT_GE(records.size(), intact);
    for (std::size_t i = 0; i < intact; ++i) {
      ExpectSameEvent(records[i], events[i]);
      EXPECT_EQ(records[i].event_number, static_cast<int64_t>(i));
    }
    if (HasFailure()) break;
  }
}

TEST(LogReaderTest, ConstructorErrorsNameTheFile) {
  TempDir dir;
  const std::string missing = (dir.path() / "missing.lcmlog").string();
  try {
    LogReader reader(missing);
    ADD_FAILURE() << "opened a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(Contains(e.what(), "cannot open LCM log '" + missing + "'"));
  }
  const std::string path = WriteLog(dir, "ok.lcmlog", SomeEvents());
  EXPECT_THROW(LogReader(path, 0), std::invalid_argument);
  EXPECT_THROW(LogReader(path, -1), std::invalid_argument);
}

TEST(LogReaderTest, WriterRefusesWhatLcmCannotLog) {
  TempDir dir;
  const std::string bad_dir = (dir.path() / "no_such_dir" / "x.lcmlog").string();
  try {
    LogWriter writer(bad_dir);
    ADD_FAILURE() << "created a file in a missing directory";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(Contains(e.what(), bad_dir));
  }
  const std::string path = (dir.path() / "w.lcmlog").string();
  LogWriter writer(path);
  const uint8_t byte = 1;
  EXPECT_THROW(writer.Write("", &byte, 1, 0), std::runtime_error);
  EXPECT_THROW(writer.Write(std::string(64, 'C'), &byte, 1, 0), std::runtime_error);
  EXPECT_NO_THROW(writer.Write(std::string(63, 'C'), &byte, 1, 0));
}

}  // namespace
}  // namespace pbvs
