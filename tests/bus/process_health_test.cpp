#include "bus/process_health.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lcm_bridge/lcm_codec.h"
#include "lcm_bridge/lcm_test_helpers.h"
#include "pbvs/robot_status_t.hpp"
#include "test_support/bus_test_support.h"
#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;

BusInputCounters Counters(int64_t base, const std::string& source, const std::string& refusal) {
  BusInputCounters c;
  c.accepted = base;
  c.malformed = base + 1;
  c.unauthenticated = base + 2;
  c.replayed = base + 3;
  c.foreign = base + 4;
  c.out_of_window = base + 5;
  c.invalid = base + 6;
  c.last_accepted_utime = base + 7;
  c.stream_source = source;
  c.last_refusal = refusal;
  return c;
}

ProcessHealth Health() {
  ProcessHealth h;
  h.utime = 123'456'789;
  h.process = "pbvs_controller";
  h.pid = 4321;
  h.uptime_s = 12.25;
  h.note = "waiting for TARGET_POSE";
  h.inputs.emplace_back("ROBOT_STATUS", Counters(10, "robot sim pid 1", "ROBOT_STATUS: stale"));
  h.inputs.emplace_back("TARGET_POSE", Counters(100, "", ""));
  return h;
}

void ExpectSameCounters(const BusInputCounters& a, const BusInputCounters& b) {
  EXPECT_EQ(a.accepted, b.accepted);
  EXPECT_EQ(a.malformed, b.malformed);
  EXPECT_EQ(a.unauthenticated, b.unauthenticated);
  EXPECT_EQ(a.replayed, b.replayed);
  EXPECT_EQ(a.foreign, b.foreign);
  EXPECT_EQ(a.out_of_window, b.out_of_window);
  EXPECT_EQ(a.invalid, b.invalid);
  EXPECT_EQ(a.last_accepted_utime, b.last_accepted_utime);
  EXPECT_EQ(a.stream_source, b.stream_source);
  EXPECT_EQ(a.last_refusal, b.last_refusal);
}

void ExpectSameHealth(const ProcessHealth& a, const ProcessHealth& b) {
  EXPECT_EQ(a.utime, b.utime);
  EXPECT_EQ(a.process, b.process);
  EXPECT_EQ(a.pid, b.pid);
  EXPECT_EQ(a.uptime_s, b.uptime_s);
  EXPECT_EQ(a.note, b.note);
  ASSERT_EQ(a.inputs.size(), b.inputs.size());
  for (std::size_t i = 0; i < a.inputs.size(); ++i) {
    EXPECT_EQ(a.inputs[i].first, b.inputs[i].first);
    ExpectSameCounters(a.inputs[i].second, b.inputs[i].second);
  }
}

TEST(ProcessHealthTest, RoundTripThroughLcmAndTheWire) {
  const ProcessHealth health = Health();
  const process_health_t message = ToLcm(health, 4096);
  EXPECT_EQ(message.num_inputs, 2);
  EXPECT_EQ(message.inputs[1].channel, "TARGET_POSE");
  ExpectSameHealth(FromLcm(message), health);
  // Through the encoder, CheckWire and the decoder, signed as a process would send it.
  test::TestPublisher publisher("pbvs_controller pid 4321");
  const std::vector<uint8_t> bytes = publisher.Bytes("PBVS_HEALTH", message);
  ExpectSameHealth(FromLcm(DecodeLcm<process_health_t>(bytes)), health);
}

TEST(ProcessHealthTest, EmptyHealthRoundTrips) {
  const ProcessHealth empty;
  const process_health_t message = ToLcm(empty, 4096);
  EXPECT_EQ(message.num_inputs, 0);
  ExpectSameHealth(FromLcm(DecodeLcm<process_health_t>(EncodeLcm(message))), empty);
}

TEST(ProcessHealthTest, OverlongStringsAreTruncatedSoTheMessagePassesCheckWire) {
  ProcessHealth health = Health();
  const std::string huge(10'000, 'x');
  health.process = huge;
  health.note = huge;
  health.inputs[0].first = huge;
  health.inputs[0].second.stream_source = huge;
  health.inputs[0].second.last_refusal = huge;
  for (const int max_string_bytes : {4096, 64, 1}) {
    SCOPED_TRACE(max_string_bytes);
    const process_health_t message = ToLcm(health, max_string_bytes);
    EXPECT_EQ(message.process.size(), static_cast<std::size_t>(max_string_bytes));
    EXPECT_EQ(message.note.size(), static_cast<std::size_t>(max_string_bytes));
    EXPECT_EQ(message.inputs[0].channel.size(), static_cast<std::size_t>(max_string_bytes));
    EXPECT_EQ(message.inputs[0].stream_source.size(), static_cast<std::size_t>(max_string_bytes));
    EXPECT_EQ(message.inputs[0].last_refusal.size(), static_cast<std::size_t>(max_string_bytes));
    // Short ones are kept whole.
    EXPECT_EQ(message.inputs[1].channel,
              std::string("TARGET_POSE").substr(0, static_cast<std::size_t>(max_string_bytes)));
    WireLimits limits;
    limits.max_string_bytes = max_string_bytes;
    test::TestPublisher publisher(std::string(static_cast<std::size_t>(max_string_bytes), 's'));
    const std::vector<uint8_t> bytes = publisher.Bytes("PBVS_HEALTH", message);
    EXPECT_NO_THROW(CheckWire<process_health_t>(bytes.data(), bytes.size(), limits));
    EXPECT_NO_THROW(FromLcm(DecodeLcm<process_health_t>(bytes, limits)));
  }
  // A limit of 0 or less leaves every string empty rather than failing.
  const process_health_t none = ToLcm(health, -5);
  EXPECT_EQ(none.process, "");
  EXPECT_EQ(none.inputs[0].last_refusal, "");
}

TEST(ProcessHealthTest, NonFiniteUptimeIsSentAsZero) {
  ProcessHealth health = Health();
  health.uptime_s = std::nan("");
  EXPECT_EQ(ToLcm(health, 4096).uptime, 0.0);
  health.uptime_s = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ToLcm(health, 4096).uptime, 0.0);
}

TEST(ProcessHealthTest, FromLcmRejectsNegativeCountsAndBadFields) {
  const process_health_t valid = ToLcm(Health(), 4096);
  {
    process_health_t m = valid;
    m.utime = -1;
    EXPECT_REJECTED(FromLcm(m), "process_health_t.utime: expected >= 0, received -1");
  }
  {
    process_health_t m = valid;
    m.num_inputs = -1;
    EXPECT_REJECTED(FromLcm(m), "process_health_t.num_inputs: expected >= 0, received -1");
  }
  {
    process_health_t m = valid;
    m.num_inputs = 3;  // but two entries
    EXPECT_REJECTED(FromLcm(m), "process_health_t.inputs: expected num_inputs entries");
  }
  for (const double uptime : {-1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    process_health_t m = valid;
    m.uptime = uptime;
    EXPECT_REJECTED(FromLcm(m), "process_health_t.uptime: expected a finite time >= 0 s");
  }
  int64_t bus_input_t::*const counts[] = {
      &bus_input_t::accepted,        &bus_input_t::malformed, &bus_input_t::unauthenticated,
      &bus_input_t::replayed,        &bus_input_t::foreign,   &bus_input_t::out_of_window,
      &bus_input_t::invalid,         &bus_input_t::last_accepted_utime};
  for (int64_t bus_input_t::*const count : counts) {
    for (const int64_t bad : {int64_t{-1}, std::numeric_limits<int64_t>::min()}) {
      process_health_t m = valid;
      m.inputs[1].*count = bad;
      EXPECT_REJECTED(FromLcm(m), "process_health_t.inputs.TARGET_POSE: expected >= 0, received " +
                                      std::to_string(bad));
    }
  }
}

TEST(ProcessHealthTest, ReporterIsDueAtStartThenOncePerPeriod) {
  HealthReporter reporter("pbvs_estimator", 77, 1.0, 5'000'000);
  const BusGate gate(BusGateOptions(), test::TestBusKey());
  EXPECT_FALSE(reporter.Due(4'999'999));
  EXPECT_TRUE(reporter.Due(5'000'000));  // the first report at start
  reporter.Report(gate, "", 5'000'000);
  EXPECT_FALSE(reporter.Due(5'999'999));
  EXPECT_TRUE(reporter.Due(6'000'000));
  // Late by 0.2 s: the next stays on the schedule (7 s), no drift.
  reporter.Report(gate, "", 6'200'000);
  EXPECT_FALSE(reporter.Due(6'999'999));
  EXPECT_TRUE(reporter.Due(7'000'000));
  // After a 10 s stall: one report, then the next half a period later, not a burst of the
  // missed ones.
  reporter.Report(gate, "", 17'000'000);
  EXPECT_FALSE(reporter.Due(17'499'999));
  EXPECT_TRUE(reporter.Due(17'500'000));
}

TEST(ProcessHealthTest, ReporterPeriodMustBePositive) {
  for (const double bad : {0.0, -1.0, std::nan("")}) {
    EXPECT_THROW(HealthReporter("p", 1, bad, 0), std::invalid_argument) << bad;
  }
}

TEST(ProcessHealthTest, ReportCarriesTheProcessAndTheGatesCounters) {
  HealthReporter reporter("pbvs_estimator", 77, 0.5, 1'000'000);
  BusGate gate(BusGateOptions(), test::TestBusKey());
  gate.Watch("ROBOT_STATUS");
  gate.Watch("IMAGE_FEATURES");
  const std::vector<uint8_t> garbage = {1, 2, 3};
  gate.Admit<robot_status_t>("ROBOT_STATUS", garbage.data(), garbage.size(), 2'000'000);
  const ProcessHealth health = reporter.Report(gate, "tracking", 3'500'000);
  EXPECT_EQ(health.utime, 3'500'000);
  EXPECT_EQ(health.process, "pbvs_estimator");
  EXPECT_EQ(health.pid, 77);
  EXPECT_DOUBLE_EQ(health.uptime_s, 2.5);
  EXPECT_EQ(health.note, "tracking");
  ASSERT_EQ(health.inputs.size(), 2u);
  EXPECT_EQ(health.inputs[0].first, "IMAGE_FEATURES");  // by channel name
  EXPECT_EQ(health.inputs[0].second.refused(), 0);
  EXPECT_EQ(health.inputs[1].first, "ROBOT_STATUS");
  EXPECT_EQ(health.inputs[1].second.malformed, 1);
  EXPECT_EQ(health.inputs[1].second.last_refusal,
            gate.inputs().at("ROBOT_STATUS").last_refusal);
  // A clock before the start gives uptime 0, not a negative one.
  HealthReporter early("p", 1, 1.0, 10'000'000);
  EXPECT_EQ(early.Report(gate, "", 9'000'000).uptime_s, 0.0);
}

TEST(ProcessHealthTest, DescribeRefusalsNamesChannelsAndKinds) {
  EXPECT_EQ(DescribeRefusals(ProcessHealth()), "");
  ProcessHealth health;
  BusInputCounters clean;
  clean.accepted = 50;
  health.inputs.emplace_back("IMAGE_FEATURES", clean);
  EXPECT_EQ(DescribeRefusals(health), "");  // nothing refused, nothing to say
  BusInputCounters status;
  status.accepted = 1234;
  status.malformed = 2;
  status.out_of_window = 1;
  status.last_refusal = "ROBOT_STATUS: utime 2.000 s behind";
  health.inputs.emplace_back("ROBOT_STATUS", status);
  EXPECT_EQ(DescribeRefusals(health),
            "ROBOT_STATUS 1234 accepted, 3 refused (2 malformed, 1 out of window): ROBOT_STATUS: "
            "utime 2.000 s behind");
  BusInputCounters pose;
  pose.unauthenticated = 4;
  pose.replayed = 5;
  pose.foreign = 6;
  pose.invalid = 7;
  pose.last_refusal = "why";
  health.inputs.emplace_back("TARGET_POSE", pose);
  const std::string text = DescribeRefusals(health);
  EXPECT_TRUE(Contains(text, "; TARGET_POSE 0 accepted, 22 refused (4 unauthenticated, 5 "
                             "replayed, 6 foreign, 7 invalid): why"));
  EXPECT_EQ(text.find("IMAGE_FEATURES"), std::string::npos);
}

}  // namespace
}  // namespace pbvs
