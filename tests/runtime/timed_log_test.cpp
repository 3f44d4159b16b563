#include "runtime/timed_log.h"

#include <cstdint>
#include <ostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace pbvs {
namespace {

constexpr int64_t kStart = 1700000000000000;  // utime

TEST(TimedLogTest, ThePrefixHasTheRunTimeAndTheWallTimeToTheMillisecond) {
  const std::string prefix = LogLinePrefix(kStart + 12345678, kStart);
  ASSERT_EQ(prefix.size(), std::string("[t+  12.346 HH:MM:SS.mmm] ").size()) << prefix;
  EXPECT_EQ(prefix.substr(0, 12), "[t+  12.346 ");
  EXPECT_EQ(prefix.substr(prefix.size() - 6), ".345] ");  // 678 us are below the ms
  EXPECT_EQ(prefix[14], ':');
  EXPECT_EQ(prefix[17], ':');
  EXPECT_EQ(LogLinePrefix(kStart, kStart).substr(0, 12), "[t+   0.000 ");
  EXPECT_EQ(LogLinePrefix(kStart - 2500000, kStart).substr(0, 12), "[t+  -2.500 ");
}

TEST(TimedLogTest, ATimedLineIsRecognised) {
  EXPECT_TRUE(IsTimedLine(LogLinePrefix(kStart + 5, kStart) + "pbvs_camera: started"));
  EXPECT_TRUE(IsTimedLine(LogLinePrefix(kStart + 5, kStart)));
  EXPECT_FALSE(IsTimedLine("pbvs_camera: [t+ 1] started"));
  EXPECT_FALSE(IsTimedLine("[t+ short"));
  EXPECT_FALSE(IsTimedLine(""));
}

TEST(TimedLogTest, TheRunStartIsAPositiveIntegerOrNothing) {
  EXPECT_EQ(ParseRunStart("1700000000000000"), std::optional<int64_t>(kStart));
  EXPECT_FALSE(ParseRunStart(nullptr));
  EXPECT_FALSE(ParseRunStart(""));
  EXPECT_FALSE(ParseRunStart("0"));
  EXPECT_FALSE(ParseRunStart("-5"));
  EXPECT_FALSE(ParseRunStart("12s"));
  EXPECT_FALSE(ParseRunStart("99999999999999999999999"));
}

TEST(TimedLogTest, EveryLineIsPrefixedOnceWhenItBegins) {
  std::stringstream sink;
  int64_t now = kStart;
  TimedLineBuffer timed(sink.rdbuf(), kStart, [&] { return now; });
  std::ostream out(&timed);
  out << "first line\n";
  now += 1500000;
  out << "second ";  // the line is timed when it begins, not when it ends
  now += 1000000;
  out << "line\nthird, partial";
  out.flush();
  const std::string text = sink.str();
  std::istringstream lines(text);
  std::vector<std::string> got;
  for (std::string line; std::getline(lines, line);) got.push_back(line);
  ASSERT_EQ(got.size(), 3u) << text;
  EXPECT_EQ(got[0].substr(0, 12), "[t+   0.000 ");
  EXPECT_EQ(got[0].substr(got[0].size() - 10), "first line");
  EXPECT_EQ(got[1].substr(0, 12), "[t+   1.500 ");
  EXPECT_EQ(got[1].substr(got[1].size() - 11), "second line");
  EXPECT_EQ(got[2].substr(0, 12), "[t+   2.500 ");
  EXPECT_EQ(text.back(), 'l');  // no newline invented
}

TEST(TimedLogTest, LinesFromSeveralThreadsEachKeepOnePrefix) {
  std::stringstream sink;
  TimedLineBuffer timed(sink.rdbuf(), kStart, [] { return kStart; });
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&timed] {
      std::ostream out(&timed);  // one stream each over the shared, locked buffer
      for (int i = 0; i < 200; ++i) out.write("0123456789\n", 11);
    });
  }
  for (std::thread& thread : threads) thread.join();
  std::istringstream lines(sink.str());
  int count = 0;
  for (std::string line; std::getline(lines, line); ++count) {
    ASSERT_EQ(line, LogLinePrefix(kStart, kStart) + "0123456789");
  }
  EXPECT_EQ(count, 800);
}

}  // namespace
}  // namespace pbvs
