#pragma once
// The joint angles between two encoder reads, for a camera exposure that falls between them
// (the estimator's joint history, estimator_node/joint_history.h, and the camera sim's truth
// buffer, sim/camera/joint_truth_buffer.h, so that both take the same q at the same time).
//
// The straight line between two reads h apart misses an accelerating arm by a h^2 / 8 (at
// 5 rad/s^2 and 100 Hz reads, 6e-5 rad: 0.03 mm at a 0.5 m lever, a bias along the motion
// that a hand-eye refinement from the target reads as an X_EC error). With a read on either
// side of the bracket, the cubic through all four (Lagrange) is exact up to a constant jerk.
// It is used only while the four are nearly evenly spaced, each outer interval within a
// factor 2 of the bracket's: then its weights stay within [-0.25, 1.25] and it amplifies no
// read's error, while a read whose stamp bunched up with its neighbour's (a sim catching up
// on missed ticks, a driver's burst) would turn the cubic into an extrapolation tenths of a
// radian off. Otherwise the straight line.

#include <cstdint>

#include <Eigen/Core>

namespace pbvs {

struct JointRead {
  int64_t utime = 0;                  // us
  const Eigen::VectorXd* position = nullptr;  // rad
};

// q at utime, before.utime < utime < after.utime; outer_before / outer_after are the reads
// just outside the bracket, or have a null position if there are none. Positions must have
// one size.
Eigen::VectorXd InterpolateJoints(const JointRead& outer_before, const JointRead& before,
                                  const JointRead& after, const JointRead& outer_after,
                                  int64_t utime);

}  // namespace pbvs
