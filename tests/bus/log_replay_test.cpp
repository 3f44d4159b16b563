#include "bus/log_replay.h"

#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bus/bus_key.h"
#include "bus/log_reader.h"
#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

// Records what the replay does to it; answers each "IN" message with one "OUT" event.
class RecordingBus final : public ReplayedBus {
 public:
  bool IsInputChannel(const std::string& channel) const override { return channel == "IN"; }
  bool IsOutputChannel(const std::string& channel) const override { return channel == "OUT"; }
  std::vector<BusEvent> OnMessage(const std::string& channel, const void*, std::size_t,
                                  int64_t now_utime) override {
    calls.push_back("message " + channel + " " + std::to_string(now_utime));
    return {BusEvent{"OUT", {1}}, BusEvent{"PBVS_HEALTH", {2}}};
  }
  std::vector<BusEvent> OnTick(int64_t now_utime) override {
    calls.push_back("tick " + std::to_string(now_utime));
    return {};
  }
  std::vector<BusEvent> Flush(int64_t now_utime) override {
    calls.push_back("flush " + std::to_string(now_utime));
    return {};
  }
  std::vector<std::string> calls;
};

void WriteLog(const std::string& path) {
  LogWriter log(path);
  const uint8_t byte = 0;
  log.Write("IN", &byte, 1, 100);
  log.Write("OTHER", &byte, 1, 130);
  log.Write("OUT", &byte, 1, 140);  // the recorded run's own output
  log.Write("IN", &byte, 1, 150);
}

TEST(LogReplayTest, TicksBeforeEveryEventByDefault) {
  test::TempDir dir;
  const std::string input = (dir.path() / "in.lcmlog").string();
  WriteLog(input);
  RecordingBus bus;
  const ReplaySummary s = ReplayLog(input, (dir.path() / "out.lcmlog").string(), &bus);
  EXPECT_EQ(bus.calls, (std::vector<std::string>{"tick 100", "message IN 100", "tick 130",
                                                  "tick 140", "tick 150", "message IN 150",
                                                  "flush 150"}));
  EXPECT_EQ(s.events_read, 4);
  EXPECT_EQ(s.input_events.at("IN"), 2);
  EXPECT_EQ(s.ticks, 4);
  EXPECT_EQ(s.events_written, 2);  // the OUT answers; PBVS_HEALTH is not written
  EXPECT_EQ(DescribeReplay(s), "4 events over 0.000 s of log (2 IN), 2 messages written");
}

TEST(LogReplayTest, APeriodTicksOnItsOwnScheduleAndCopiesTheInputs) {
  test::TempDir dir;
  const std::string input = (dir.path() / "in.lcmlog").string();
  WriteLog(input);
  RecordingBus bus;
  ReplayOptions options;
  options.tick_period_utime = 20;
  options.copy_inputs = true;
  const std::string output = (dir.path() / "out.lcmlog").string();
  const ReplaySummary s = ReplayLog(input, output, &bus, options);
  EXPECT_EQ(bus.calls, (std::vector<std::string>{"tick 100", "message IN 100", "tick 120",
                                                  "tick 140", "message IN 150", "flush 150"}));
  EXPECT_EQ(s.ticks, 3);
  EXPECT_EQ(s.events_copied, 3);  // all but the recorded OUT
  LogReader out(output);
  LogRecord record;
  std::vector<std::string> written;
  while (out.Next(&record)) written.push_back(record.channel + "@" + std::to_string(record.timestamp));
  EXPECT_EQ(written, (std::vector<std::string>{"IN@100", "OUT@100", "OTHER@130", "IN@150",
                                               "OUT@150"}));
}

TEST(LogReplayTest, BadArgumentsAreRefused) {
  test::TempDir dir;
  const std::string input = (dir.path() / "in.lcmlog").string();
  WriteLog(input);
  RecordingBus bus;
  EXPECT_THROW(ReplayLog(input, input, &bus), std::runtime_error);
  ReplayOptions backwards;
  backwards.tick_period_utime = -1;
  EXPECT_THROW(ReplayLog(input, (dir.path() / "o.lcmlog").string(), &bus, backwards),
               std::invalid_argument);
  EXPECT_THROW(ReplayLog((dir.path() / "none.lcmlog").string(), (dir.path() / "o.lcmlog").string(),
                         &bus),
               std::runtime_error);
}

TEST(LogReplayTest, TheEndpointUsesTheKeyBesideTheLogOrSaysItHasNone) {
  test::TempDir dir;
  const std::string input = (dir.path() / "run.lcmlog").string();
  std::string warning;
  const BusEndpoint without = ReplayEndpoint({"pbvs_x", 0, {}, 1.0, 1}, input, "", &warning);
  EXPECT_FALSE(without.has_key());
  EXPECT_NE(warning.find("not authenticated"), std::string::npos) << warning;
  EXPECT_FALSE(without.gate().options().require_authentication);
  CreateBusKeyFile((dir.path() / "bus.key").string());
  const BusEndpoint beside = ReplayEndpoint({"pbvs_x", 0, {}, 1.0, 1}, input, "", &warning);
  EXPECT_TRUE(beside.has_key());
  EXPECT_EQ(warning, "");
  EXPECT_THROW(ReplayEndpoint({"pbvs_x", 0, {}, 1.0, 1}, input,
                              (dir.path() / "missing.key").string(), &warning),
               std::runtime_error);
}

}  // namespace
}  // namespace pbvs
