#include "experiment/scene_distribution.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "camera/pinhole_camera.h"
#include "robot/serial_arm.h"
#include "test_support/scenario_fixtures.h"

namespace pbvs {
namespace {

Scenario Base(double duration = 10.0) {
  Scenario scenario = test::ShippedScenario("random_scenes");
  scenario.duration = duration;
  return scenario;
}

TEST(SceneDistributionTest, TheShippedScenarioDrawsFromTheIssuesRanges) {
  const Scenario base = Base();  // kept: o refers into it
  const SceneDistributionOptions& o = *base.scene_distribution;
  EXPECT_EQ(o.min_features, 4);
  EXPECT_EQ(o.max_features, 8);
  EXPECT_DOUBLE_EQ(o.min_extent, 0.04);
  EXPECT_DOUBLE_EQ(o.max_extent, 0.15);
  EXPECT_DOUBLE_EQ(o.max_height, 0.04);
  EXPECT_DOUBLE_EQ(o.min_status_rate, 50.0);
  EXPECT_DOUBLE_EQ(o.max_status_rate, 1000.0);
  EXPECT_EQ(o.families.size(), 3u);
}

TEST(SceneDistributionTest, TheSameSeedDrawsTheSameScene) {
  const Scenario base = Base();
  const DrawnScene a = DrawScene(base, *base.scene_distribution, 7);
  const DrawnScene b = DrawScene(base, *base.scene_distribution, 7);
  const DrawnScene c = DrawScene(base, *base.scene_distribution, 8);
  EXPECT_EQ(a.Describe(), b.Describe());
  ASSERT_EQ(a.q_true.size(), b.q_true.size());
  EXPECT_TRUE(a.q_true.back().isApprox(b.q_true.back(), 0.0));
  EXPECT_NE(a.Describe(), c.Describe());
}

// Over many seeds: the target in the frame its frame features define, non-coplanar, every
// feature in the image and every joint in its limits at every frame, the encoder reading
// near the truth.
TEST(SceneDistributionTest, EveryDrawnSceneIsWhatItSays) {
  const Scenario base = Base();
  const SceneDistributionOptions& o = *base.scene_distribution;
  std::set<std::string> families;
  std::set<int> sizes;
  for (uint64_t seed = 1; seed <= 24; ++seed) {
    const DrawnScene scene = DrawScene(base, o, seed);
    SCOPED_TRACE(scene.Describe());
    const Scenario& s = scene.scenario;
    families.insert(ToString(scene.family));
    const int p = static_cast<int>(s.target.labels.size());
    sizes.insert(p);
    EXPECT_GE(p, o.min_features);
    EXPECT_LE(p, o.max_features);
    EXPECT_GE(scene.extent, o.min_extent);
    EXPECT_LE(scene.extent, o.max_extent);
    const TargetLayout layout = s.target.layout();  // throws if the frame labels are wrong
    for (int j = 0; j < p; ++j) {
      const Vector3 point = s.target.points_O.col(j);
      if (s.target.labels[j] == s.target.origin_label) {
        EXPECT_LT(point.norm(), 1e-12);
      }
      if (s.target.labels[j] == s.target.axis_label) {
        EXPECT_GT(point.x(), 0.0);
        EXPECT_LT(point.tail<2>().norm(), 1e-12);
      }
      if (s.target.labels[j] == s.target.plane_label) {
        EXPECT_GT(point.y(), 0.0);
        EXPECT_LT(std::abs(point.z()), 1e-12);
      }
    }
    EXPECT_GT(s.target.points_O.row(2).cwiseAbs().maxCoeff(), 1e-3) << "coplanar with its frame";
    const SerialArm arm(s.robot.arm);
    const PinholeCamera camera(s.camera.intrinsics);
    ASSERT_EQ(scene.q_true.size(), scene.q_encoder.size());
    ASSERT_EQ(static_cast<int>(scene.q_true.size()),
              static_cast<int>(std::floor(s.duration * s.camera_rate)) + 1);
    for (size_t i = 0; i < scene.q_true.size(); i += 7) {
      const JointVector& q = scene.q_true[i];
      EXPECT_TRUE(arm.WithinLimits(q));
      const Pose X_CO = (arm.ForwardKinematics(q) * s.camera.X_EC).inverse() * s.X_BO;
      for (int j = 0; j < p; ++j) {
        const Vector3 p_C = X_CO * s.target.points_O.col(j);
        ASSERT_GT(p_C.z(), 0.05);
        const Vector2 uv = camera.Project(p_C);
        EXPECT_TRUE(camera.IsInImage(uv)) << "frame " << i << " feature " << j;
      }
      // Off-grid interpolation of a reading sampled at >= 50 Hz and quantised.
      EXPECT_LT((scene.q_encoder[i] - q).cwiseAbs().maxCoeff(), 2e-3) << "frame " << i;
    }
  }
  EXPECT_EQ(families.size(), 3u);
  EXPECT_GE(sizes.size(), 3u);
}

TEST(SceneDistributionTest, AFastReadingOfExactEncodersIsTheTruth) {
  Scenario base = Base(4.0);
  SceneDistributionOptions o = *base.scene_distribution;
  o.min_status_rate = o.max_status_rate = 1e6;
  o.min_encoder_bits = o.max_encoder_bits = 0;
  for (SceneMotionFamily family :
       {SceneMotionFamily::kEllipse, SceneMotionFamily::kCone, SceneMotionFamily::kJointSines}) {
    o.families = {family};
    const DrawnScene scene = DrawScene(base, o, 3);
    EXPECT_EQ(scene.family, family);
    EXPECT_EQ(scene.scenario.encoder_resolution, 0.0);
    for (size_t i = 0; i < scene.q_true.size(); ++i) {
      EXPECT_LT((scene.q_encoder[i] - scene.q_true[i]).cwiseAbs().maxCoeff(), 1e-6)
          << ToString(family) << " frame " << i;
    }
  }
}

TEST(SceneDistributionTest, BadOptionsNameTheField) {
  const Scenario base = Base();
  SceneDistributionOptions o = *base.scene_distribution;
  o.min_features = 3;
  try {
    DrawScene(base, o, 1);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_features"), std::string::npos) << e.what();
  }
  o = *base.scene_distribution;
  o.max_extent = 0.5 * o.min_extent;
  EXPECT_THROW(DrawScene(base, o, 1), std::invalid_argument);
  o = *base.scene_distribution;
  o.families.clear();
  EXPECT_THROW(DrawScene(base, o, 1), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
