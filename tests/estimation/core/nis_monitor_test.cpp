#include "estimation/core/nis_monitor.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::ExpectThrowWithMessage;

// NIS of a dof-dimensional innovation whose covariance is `scale` times the one assumed.
double SampleNis(std::mt19937* rng, int dof, double scale) {
  std::normal_distribution<double> normal(0.0, 1.0);
  double nis = 0.0;
  for (int i = 0; i < dof; ++i) {
    const double x = normal(*rng);
    nis += scale * x * x;
  }
  return nis;
}

TEST(NisMonitorTest, InnovationsOfTheAssumedSizeAreConsistent) {
  NisMonitor monitor(NisMonitorOptions{});
  std::mt19937 rng(3);
  int flagged = 0;
  for (int k = 0; k < 3000; ++k) {
    monitor.Add(SampleNis(&rng, 15, 1.0), 15);
    flagged += monitor.too_large() || monitor.too_small() ? 1 : 0;
  }
  // 3000 overlapping windows at a 1e-3 false-alarm rate per side: a few at most.
  EXPECT_LE(flagged, 30);
  EXPECT_NEAR(monitor.nis_per_dof(), 1.0, 0.15);
}

TEST(NisMonitorTest, InnovationsTwiceTheConfiguredStdAreTooLargeAndSaySo) {
  NisMonitor monitor(NisMonitorOptions{});
  std::mt19937 rng(4);
  for (int k = 0; k < 29; ++k) monitor.Add(SampleNis(&rng, 15, 4.0), 15);
  EXPECT_FALSE(monitor.too_large()) << "not judged before the window is full";
  EXPECT_EQ(monitor.Describe(0.5), "");
  monitor.Add(SampleNis(&rng, 15, 4.0), 15);
  EXPECT_TRUE(monitor.too_large());
  EXPECT_FALSE(monitor.too_small());
  const std::string why = monitor.Describe(0.5);
  EXPECT_NE(why.find("too large for the 0.5 px pixel noise configured"), std::string::npos) << why;
  EXPECT_NE(why.find("model convergence withheld"), std::string::npos) << why;
  // sqrt(NIS/dof) * 0.5 px: about the 1 px the innovations were drawn with.
  const double fitted = 0.5 * std::sqrt(monitor.nis_per_dof());
  EXPECT_NEAR(fitted, 1.0, 0.1);
  // Consistent innovations push the large ones out of the window.
  for (int k = 0; k < 30; ++k) monitor.Add(SampleNis(&rng, 15, 1.0), 15);
  EXPECT_FALSE(monitor.too_large());
}

TEST(NisMonitorTest, SmallInnovationsAreOnlyUnderconfidence) {
  NisMonitor monitor(NisMonitorOptions{});
  std::mt19937 rng(5);
  for (int k = 0; k < 30; ++k) monitor.Add(SampleNis(&rng, 15, 0.25), 15);
  EXPECT_TRUE(monitor.too_small());
  EXPECT_FALSE(monitor.too_large());
  EXPECT_NE(monitor.Describe(1.0).find("only underconfident"), std::string::npos);
}

TEST(NisMonitorTest, ANonFiniteNisIsTooLargeUntilItLeavesTheWindow) {
  NisMonitorOptions options;
  options.window = 5;
  NisMonitor monitor(options);
  for (int k = 0; k < 4; ++k) monitor.Add(15.0, 15);
  monitor.Add(std::numeric_limits<double>::quiet_NaN(), 15);
  EXPECT_TRUE(monitor.too_large());
  EXPECT_NE(monitor.Describe(0.5).find("not finite"), std::string::npos);
  for (int k = 0; k < 4; ++k) monitor.Add(15.0, 15);
  EXPECT_TRUE(monitor.too_large());
  monitor.Add(15.0, 15);
  EXPECT_FALSE(monitor.too_large());
  monitor.Reset();
  EXPECT_FALSE(monitor.full());
  EXPECT_TRUE(std::isnan(monitor.nis_per_dof()));
}

TEST(NisMonitorTest, AWindowOfZeroIsOff) {
  NisMonitorOptions options;
  options.window = 0;
  NisMonitor monitor(options);
  for (int k = 0; k < 100; ++k) monitor.Add(1e6, 15);
  EXPECT_FALSE(monitor.too_large());
  EXPECT_EQ(monitor.Describe(0.5), "");
}

TEST(NisMonitorTest, InvalidOptionsThrow) {
  NisMonitorOptions options;
  options.window = -1;
  ExpectThrowWithMessage<std::invalid_argument>([&] { NisMonitor{options}; },
                                                {"window: expected", "received -1"});
  options = NisMonitorOptions{};
  options.false_alarm = 0.7;
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { NisMonitor{options}; }, {"false_alarm: expected a probability in (0, 0.5)", "received 0.7"});
}

}  // namespace
}  // namespace pbvs
