#include "estimation/estimator_factory.h"

#include <gtest/gtest.h>

#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

TEST(EstimatorFactoryTest, NamesRoundTrip) {
  for (const std::string& name : EstimatorMethodNames()) {
    EXPECT_EQ(ToString(ParseEstimatorMethod(name)), name);
  }
}

TEST(EstimatorFactoryTest, UnknownNameListsTheKnownOnes) {
  const std::string message =
      test::ErrorOf<std::invalid_argument>([] { ParseEstimatorMethod("kalman"); });
  EXPECT_TRUE(test::Contains(message, "expected one of dekf"));
  EXPECT_TRUE(test::Contains(message, "received \"kalman\""));
}

}  // namespace
}  // namespace pbvs
