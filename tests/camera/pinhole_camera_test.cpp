#include "camera/pinhole_camera.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_support/paper_target.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::ExpectThrowWithMessage;
using test::NumericalJacobian;
using test::TestCamera;
using test::TestIntrinsics;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(PinholeCameraTest, ProjectsWithTheOrdinaryPinhole) {
  CameraIntrinsics intrinsics = TestIntrinsics();
  intrinsics.px = 700.0;  // distinct px, py catch a swapped axis
  intrinsics.py = 900.0;
  const PinholeCamera camera(intrinsics);
  const Vector2 uv = camera.Project(Vector3(0.1, -0.05, 0.5));
  EXPECT_NEAR(uv.x(), 320.0 + 700.0 * 0.2, 1e-12);
  EXPECT_NEAR(uv.y(), 240.0 - 900.0 * 0.1, 1e-12);
  EXPECT_TRUE(camera.Project(Vector3(0, 0, 2.0)).isApprox(Vector2(320.0, 240.0)));
}

TEST(PinholeCameraTest, RayIsTheInverseOfProject) {
  const PinholeCamera camera = TestCamera();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> lateral(-0.3, 0.3), depth(0.05, 3.0);
  for (int i = 0; i < 200; ++i) {
    const Vector3 p_C(lateral(rng), lateral(rng), depth(rng));
    const Vector3 ray = camera.Ray(camera.Project(p_C));
    EXPECT_DOUBLE_EQ(ray.z(), 1.0);
    EXPECT_TRUE((p_C.z() * ray).isApprox(p_C, 1e-12));
  }
  std::uniform_real_distribution<double> u(0.0, 640.0), v(0.0, 480.0);
  for (int i = 0; i < 200; ++i) {
    const Vector2 uv(u(rng), v(rng));
    EXPECT_TRUE(camera.Project(3.0 * camera.Ray(uv)).isApprox(uv, 1e-12));
  }
}

TEST(PinholeCameraTest, ProjectJacobianMatchesFiniteDifferences) {
  CameraIntrinsics intrinsics = TestIntrinsics();
  intrinsics.py = 850.0;
  const PinholeCamera camera(intrinsics);
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> lateral(-0.2, 0.2), depth(0.1, 1.0);
  for (int i = 0; i < 50; ++i) {
    const Vector3 p_C(lateral(rng), lateral(rng), depth(rng));
    const Eigen::MatrixXd numerical = NumericalJacobian(
        [&](const Eigen::VectorXd& p) -> Eigen::VectorXd { return camera.Project(p); }, p_C,
        1e-7);
    const Eigen::MatrixXd analytic = camera.ProjectJacobian(p_C);
    EXPECT_LT((analytic - numerical).norm(), 1e-5 * analytic.norm()) << p_C.transpose();
  }
}

TEST(PinholeCameraTest, RayJacobianMatchesFiniteDifferences) {
  CameraIntrinsics intrinsics = TestIntrinsics();
  intrinsics.px = 750.0;
  const PinholeCamera camera(intrinsics);
  const Eigen::MatrixXd numerical = NumericalJacobian(
      [&](const Eigen::VectorXd& uv) -> Eigen::VectorXd { return camera.Ray(uv); },
      Vector2(100.0, 400.0), 1e-3);
  EXPECT_LT((Eigen::MatrixXd(camera.RayJacobian()) - numerical).norm(), 1e-12);
  EXPECT_NEAR(camera.RayJacobian()(0, 0), 1.0 / 750.0, 1e-15);
}

TEST(PinholeCameraTest, PointBehindOrOnTheCameraThrowsDomainError) {
  const PinholeCamera camera = TestCamera();
  for (const Vector3& p_C : {Vector3(0.1, 0.1, -0.5), Vector3(0.1, 0.1, 0.0),
                             Vector3(0.0, 0.0, 1e-9)}) {
    ExpectThrowWithMessage<std::domain_error>([&] { camera.Project(p_C); },
                                              {"expected", "in front of the camera"});
    EXPECT_THROW(camera.ProjectJacobian(p_C), std::domain_error);
  }
}

TEST(PinholeCameraTest, NonFinitePointThrowsInsteadOfReturningNaN) {
  const PinholeCamera camera = TestCamera();
  EXPECT_THROW(camera.Project(Vector3(kNaN, 0.0, 1.0)), std::domain_error);
  EXPECT_THROW(camera.Project(Vector3(0.0, 0.0, kNaN)), std::domain_error);
  EXPECT_THROW(camera.ProjectJacobian(Vector3(0.0, kNaN, 1.0)), std::domain_error);
  EXPECT_THROW(camera.Project(Vector3(0.0, 0.0, std::numeric_limits<double>::infinity())),
               std::domain_error);
}

TEST(PinholeCameraTest, InvalidIntrinsicsThrowNamingTheField) {
  struct Case {
    const char* field;
    void (*spoil)(CameraIntrinsics*);
  };
  const Case cases[] = {
      {"px", [](CameraIntrinsics* k) { k->px = 0.0; }},
      {"px", [](CameraIntrinsics* k) { k->px = -800.0; }},
      {"py", [](CameraIntrinsics* k) { k->py = kNaN; }},
      {"width", [](CameraIntrinsics* k) { k->width = 0; }},
      {"height", [](CameraIntrinsics* k) { k->height = -1; }},
      {"u0", [](CameraIntrinsics* k) { k->u0 = kNaN; }},
      {"v0", [](CameraIntrinsics* k) { k->v0 = std::numeric_limits<double>::infinity(); }},
  };
  for (const Case& c : cases) {
    CameraIntrinsics intrinsics = TestIntrinsics();
    c.spoil(&intrinsics);
    ExpectThrowWithMessage<std::invalid_argument>([&] { PinholeCamera camera(intrinsics); },
                                                  {c.field, "expected"});
  }
}

TEST(PinholeCameraTest, IsInImageHonoursBoundsAndMargin) {
  const PinholeCamera camera = TestCamera();
  EXPECT_TRUE(camera.IsInImage(Vector2(0.0, 0.0)));
  EXPECT_TRUE(camera.IsInImage(Vector2(639.0, 479.0)));
  EXPECT_FALSE(camera.IsInImage(Vector2(639.5, 200.0)));
  EXPECT_FALSE(camera.IsInImage(Vector2(-0.1, 200.0)));
  EXPECT_FALSE(camera.IsInImage(Vector2(5.0, 200.0), 10.0));
  EXPECT_TRUE(camera.IsInImage(Vector2(15.0, 200.0), 10.0));
  EXPECT_FALSE(camera.IsInImage(Vector2(kNaN, 200.0)));
}

}  // namespace
}  // namespace pbvs
