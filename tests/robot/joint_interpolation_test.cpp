#include "robot/joint_interpolation.h"

#include <cmath>

#include <gtest/gtest.h>

namespace pbvs {
namespace {

// A joint path up to a constant jerk, and a read of it at t (us).
Eigen::VectorXd Path(int64_t utime) {
  const double t = 1e-6 * static_cast<double>(utime);
  Eigen::VectorXd q(2);
  q << 0.3 + 0.5 * t + 2.5 * t * t - 4.0 * t * t * t, -1.0 + 0.2 * t * t;
  return q;
}

TEST(JointInterpolationTest, TheCubicFollowsAnAcceleratingArmExactly) {
  const Eigen::VectorXd q0 = Path(0), q1 = Path(10000), q2 = Path(20000), q3 = Path(30000);
  for (const int64_t t : {10001, 12500, 15000, 19999}) {
    const Eigen::VectorXd q = InterpolateJoints({0, &q0}, {10000, &q1}, {20000, &q2}, {30000, &q3}, t);
    EXPECT_LT((q - Path(t)).cwiseAbs().maxCoeff(), 1e-12) << t;
  }
  // The straight line misses it by a h^2 / 8 at the middle (a = 5 - 24 t rad/s^2 here).
  const Eigen::VectorXd linear = InterpolateJoints({}, {10000, &q1}, {20000, &q2}, {}, 15000);
  EXPECT_GT((linear - Path(15000)).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(JointInterpolationTest, UnevenReadsFallBackToTheStraightLine) {
  const Eigen::VectorXd q0 = Path(0), q1 = Path(10000), q2 = Path(20000);
  // A read bunched up with the bracket's end (a sim catching up on missed ticks): a cubic
  // through it would extrapolate; the straight line is taken instead.
  const Eigen::VectorXd q3 = Path(20050);
  const Eigen::VectorXd q =
      InterpolateJoints({0, &q0}, {10000, &q1}, {20000, &q2}, {20050, &q3}, 15000);
  EXPECT_LT((q - 0.5 * (q1 + q2)).cwiseAbs().maxCoeff(), 1e-15);
  // Within a factor 2 it is still the cubic.
  const Eigen::VectorXd q4 = Path(25000);
  const Eigen::VectorXd cubic =
      InterpolateJoints({0, &q0}, {10000, &q1}, {20000, &q2}, {25000, &q4}, 15000);
  EXPECT_LT((cubic - Path(15000)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(JointInterpolationTest, ItAmplifiesNoReadsError) {
  // Unit error on one read at a time: the result moves by its weight, at most 1.25.
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1), one = Eigen::VectorXd::Ones(1);
  for (int k = 0; k < 4; ++k) {
    const Eigen::VectorXd* q[4] = {&zero, &zero, &zero, &zero};
    q[k] = &one;
    for (const int64_t t : {10500, 13000, 15000, 17000, 19500}) {
      for (const int64_t outer : {5000, 10000, 20000}) {
        const double w = InterpolateJoints({10000 - outer, q[0]}, {10000, q[1]}, {20000, q[2]},
                                           {20000 + outer, q[3]}, t)[0];
        EXPECT_LE(std::abs(w), 1.25) << k << " " << t << " " << outer;
      }
    }
  }
}

}  // namespace
}  // namespace pbvs
