#include "evaluation/refined_hand_eye.h"

#include <gtest/gtest.h>

#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;

ModelEstimate Model(HandEyeState state, double x, const std::string& message) {
  ModelEstimate model;
  model.utime = static_cast<int64_t>(1e6 * (1.0 + x));
  model.X_EC = MakePose(Matrix3::Identity(), Vector3(x, 0.045, 0.03));
  model.std_p_EC = Vector3(1e-4, 1e-4, 2e-4);
  model.hand_eye_state = state;
  model.hand_eye_message = message;
  return model;
}

TEST(RefinedHandEyeTest, TakesTheLastRefinedModel) {
  BusLog log;
  log.target_model = {Model(HandEyeState::kRefining, 0.0, "not trusted yet"),
                      Model(HandEyeState::kRefined, 0.001, "trusted"),
                      Model(HandEyeState::kRefined, 0.002, "trusted"),
                      Model(HandEyeState::kRefined, 0.003, "not trusted yet")};
  std::string why;
  const auto refined = LatestRefinedHandEye(log, &why);
  ASSERT_TRUE(refined) << why;
  EXPECT_EQ(refined->model.X_EC.translation().x(), 0.003);
  EXPECT_EQ(refined->refined_messages, 3);
  EXPECT_EQ(refined->total_messages, 4);
  EXPECT_TRUE(Contains(DescribeRefinedHandEye(*refined), "p_EC = [0.00300, 0.04500, 0.03000] m"));
  EXPECT_TRUE(Contains(DescribeRefinedHandEye(*refined), "3 of 4 TARGET_MODELs refined"));
}

TEST(RefinedHandEyeTest, SaysWhyThereIsNone) {
  BusLog log;
  std::string why;
  EXPECT_FALSE(LatestRefinedHandEye(log, &why));
  EXPECT_TRUE(Contains(why, "no valid TARGET_MODEL"));
  log.target_model = {Model(HandEyeState::kRefining, 0.0, "hand-eye refinement over 40 views: "
                                                          "not trusted yet")};
  EXPECT_FALSE(LatestRefinedHandEye(log, &why));
  EXPECT_TRUE(Contains(why, "none of the log's 1 TARGET_MODEL messages has hand_eye_state REFINED"));
  EXPECT_TRUE(Contains(why, "REFINING, hand-eye refinement over 40 views: not trusted yet"));
  log.target_model = {Model(HandEyeState::kConfig, 0.0, "")};
  EXPECT_FALSE(LatestRefinedHandEye(log, &why));
  EXPECT_TRUE(Contains(why, "hand_eye.enabled"));
}

}  // namespace
}  // namespace pbvs
