#include "robot/joint_interpolation.h"

namespace pbvs {
namespace {

// Each outer interval within this factor of the bracket's (see the header).
constexpr double kMaxSpacingRatio = 2.0;

bool EvenlySpaced(double outer, double bracket) {
  return outer >= bracket / kMaxSpacingRatio && outer <= bracket * kMaxSpacingRatio;
}

}  // namespace

Eigen::VectorXd InterpolateJoints(const JointRead& outer_before, const JointRead& before,
                                  const JointRead& after, const JointRead& outer_after,
                                  int64_t utime) {
  const double bracket = static_cast<double>(after.utime - before.utime);
  const double x = static_cast<double>(utime - before.utime);
  const bool cubic = outer_before.position != nullptr && outer_after.position != nullptr &&
                     EvenlySpaced(static_cast<double>(before.utime - outer_before.utime), bracket) &&
                     EvenlySpaced(static_cast<double>(outer_after.utime - after.utime), bracket);
  if (!cubic) {
    const double s = x / bracket;
    return (1.0 - s) * *before.position + s * *after.position;
  }
  const JointRead* reads[4] = {&outer_before, &before, &after, &outer_after};
  double t[4];
  for (int i = 0; i < 4; ++i) t[i] = static_cast<double>(reads[i]->utime - before.utime);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(before.position->size());
  for (int i = 0; i < 4; ++i) {
    double weight = 1.0;
    for (int j = 0; j < 4; ++j) {
      if (j != i) weight *= (x - t[j]) / (t[i] - t[j]);
    }
    q += weight * *reads[i]->position;
  }
  return q;
}

}  // namespace pbvs
