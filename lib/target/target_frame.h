#pragma once
// The target frame O from p >= 3 points (paper section II.B, Fig. 2, eq. 7-9): origin at the
// origin feature, +x towards the axis feature, the xy-plane through the plane feature with
// the plane feature on the +y side (the +sin(beta) choice of eq. 7), z = x cross y.

#include <Eigen/Core>

#include "geometry/pose.h"
#include "target/target_layout.h"

namespace pbvs {

struct TargetFrame {
  Pose X_AO;                  // the target frame in the frame A the points were given in
  Eigen::Matrix3Xd points_O;  // the same points in O (eq. 9); the frame fixes 6 zeros
};

// Frame features closer than this (m), or a plane feature closer than this to the x axis,
// make the frame undefined.
constexpr double kMinFrameFeatureSeparation = 1e-6;

// points_A: 3 x p in layout order. Throws std::domain_error if the frame features coincide
// or are collinear, std::invalid_argument if sizes are wrong or values not finite.
TargetFrame EstablishTargetFrame(const TargetLayout& layout, const Eigen::Matrix3Xd& points_A);

// d(X_AO(points_A) * p_O) / d(points_A) (3 x 3p, columns in the stacked order
// [X_1 Y_1 Z_1 X_2 ...]): how a point fixed in O moves in A when the frame-defining points
// move. Only the origin, axis and plane columns are non-zero. Used to carry the frame's own
// uncertainty into the model EKF's measurement noise.
Eigen::MatrixXd TargetFramePointJacobian(const TargetLayout& layout,
                                         const Eigen::Matrix3Xd& points_A, const Vector3& p_O);

}  // namespace pbvs
