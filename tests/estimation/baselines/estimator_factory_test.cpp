#include "estimation/baselines/estimator_factory.h"

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_support/config_test_support.h"
#include "test_support/paper_target.h"
#include "test_support/synthetic_scene.h"

namespace pbvs {
namespace {

TEST(EstimatorFactoryTest, NamesRoundTrip) {
  for (const std::string& name : EstimatorMethodNames()) {
    EXPECT_EQ(ToString(ParseEstimatorMethod(name)), name);
  }
}

TEST(EstimatorFactoryTest, KnowsTheDecoupledEkfAndItsBaselines) {
  EXPECT_EQ(EstimatorMethodNames(),
            (std::vector<std::string>{"dekf", "augmented", "dual", "ideal_model"}));
}

TEST(EstimatorFactoryTest, MakesTheEstimatorItsNameSays) {
  const test::SyntheticScene scene;
  for (const std::string& name : EstimatorMethodNames()) {
    const std::unique_ptr<TargetEstimator> estimator =
        MakeEstimator(ParseEstimatorMethod(name), scene.camera(), test::PaperLayout(), scene.X_EC(),
                      EstimatorOptions(), scene.points_O());
    ASSERT_NE(estimator, nullptr);
    EXPECT_EQ(estimator->name(), name);
    EXPECT_FALSE(estimator->initialized());
  }
}

TEST(EstimatorFactoryTest, TheIdealModelNeedsTheTrueModel) {
  const test::SyntheticScene scene;
  const auto make = [&](const Eigen::Matrix3Xd& points_O) {
    MakeEstimator(EstimatorMethod::kIdealModel, scene.camera(), test::PaperLayout(), scene.X_EC(),
                  EstimatorOptions(), points_O);
  };
  std::string message = test::ErrorOf<std::invalid_argument>([&] { make(Eigen::Matrix3Xd()); });
  EXPECT_TRUE(test::Contains(message, "ideal_model: expected the true model (3 x 5 points"));
  EXPECT_TRUE(test::Contains(message, "received none"));
  message = test::ErrorOf<std::invalid_argument>([&] { make(scene.points_O().leftCols(3)); });
  EXPECT_TRUE(test::Contains(message, "received 3 x 3"));
  // The others ignore it.
  EXPECT_NO_THROW(MakeEstimator(EstimatorMethod::kDual, scene.camera(), test::PaperLayout(),
                                scene.X_EC(), EstimatorOptions()));
}

TEST(EstimatorFactoryTest, UnknownNameListsTheKnownOnes) {
  const std::string message =
      test::ErrorOf<std::invalid_argument>([] { ParseEstimatorMethod("kalman"); });
  EXPECT_TRUE(test::Contains(message, "expected one of dekf"));
  EXPECT_TRUE(test::Contains(message, "received \"kalman\""));
}

}  // namespace
}  // namespace pbvs
