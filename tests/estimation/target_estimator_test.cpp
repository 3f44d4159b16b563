// The TargetEstimator contract (target_estimator.h), checked on every estimator the factory
// makes: the decoupled EKF and each baseline, through the same tests.
#include "estimation/target_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "estimation/baselines/estimator_factory.h"
#include "test_support/estimator_contract.h"
#include "test_support/orbit_frames.h"
#include "test_support/paper_target.h"
#include "test_support/synthetic_scene.h"

namespace pbvs {
namespace {

template <EstimatorMethod kMethod>
struct Method {
  static constexpr EstimatorMethod value = kMethod;
};
using Methods = ::testing::Types<Method<EstimatorMethod::kDecoupled>, Method<EstimatorMethod::kAugmented>,
                                 Method<EstimatorMethod::kDual>, Method<EstimatorMethod::kIdealModel>>;

struct MethodName {
  template <typename T>
  static std::string GetName(int) {
    return ToString(T::value);
  }
};

template <typename T>
class TargetEstimatorContractTest : public ::testing::Test {
 protected:
  // Noise-free frames of the synthetic orbit, the rough start, lost_timeout 0.5 s; the ideal
  // model estimator gets the true model.
  std::unique_ptr<TargetEstimator> Make(bool ego_motion) const {
    return MakeEstimator(T::value, scene_.camera(), test::PaperLayout(), scene_.X_EC(),
                         test::NoiseFreeEstimatorOptions(ego_motion, 0.5), scene_.points_O());
  }
  const test::SyntheticScene scene_;
};
TYPED_TEST_SUITE(TargetEstimatorContractTest, Methods, MethodName);

TYPED_TEST(TargetEstimatorContractTest, IsNamedAsTheFactoryNamesIt) {
  EXPECT_EQ(this->Make(false)->name(), ToString(TypeParam::value));
}

TYPED_TEST(TargetEstimatorContractTest, BadFramesThrowAndChangeNothing) {
  test::ExpectBadFramesThrowAndChangeNothing(this->Make(false).get(), this->scene_);
}

TYPED_TEST(TargetEstimatorContractTest, StartFromAndReset) {
  test::ExpectStartFromAndReset(this->Make(true).get(), this->scene_,
                                /*takes_start_model=*/TypeParam::value != EstimatorMethod::kIdealModel);
}

TYPED_TEST(TargetEstimatorContractTest, LostAfterTheTimeoutWithoutUpdatesAndBackToTracking) {
  test::ExpectLostAfterTheTimeout(this->Make(false).get(), this->scene_);
}

TYPED_TEST(TargetEstimatorContractTest, ANumericFailureResetsItAndIsReported) {
  // A start at theta = 90 deg and no end-effector motion: the ego-motion transition meets
  // gimbal lock, and the estimator starts again rather than carry on.
  const std::unique_ptr<TargetEstimator> estimator = this->Make(true);
  const View first = test::OrbitFrameAt(this->scene_, 0);
  StartEstimate start = test::PerturbedStart(this->scene_, test::PaperLayout(), first);
  start.X_EO = MakePose(RotationFromRpy(Vector3(0.3, M_PI / 2.0, 0.2)), Vector3(0.0, 0.0, 0.25));
  estimator->StartFrom(start, first);
  View same_place = first;
  same_place.utime += test::kOrbitFramePeriodUs;
  const EstimatorFrameReport report = estimator->ProcessFrame(same_place);
  EXPECT_TRUE(report.reset_non_finite);
  EXPECT_FALSE(estimator->initialized());
  EXPECT_EQ(estimator->status(), EstimatorStatus::kInitialising);
  EXPECT_TRUE(estimator->pose().allFinite());
  EXPECT_TRUE(estimator->ProcessFrame(test::OrbitFrameAt(this->scene_, 2)).initialized_now);
}

}  // namespace
}  // namespace pbvs
