#pragma once
// The Cramér-Rao lower bound of the target model coordinates beta_O for a given set of
// camera poses, camera and pixel noise: the inverse of the Fisher information of all the
// image measurements, with the target's unknown pose X_BO estimated alongside (the model is
// only defined up to the frame its own points fix, so the pose is a nuisance parameter).
// Camera poses X_BC come from the encoders and are taken as known.

#include <Eigen/Core>
#include <vector>

#include "camera/pinhole_camera.h"
#include "geometry/pose.h"
#include "target/target_layout.h"

namespace pbvs {

// Unknowns: beta_O (3p - 6), then the target pose's local perturbation X_BO * exp(delta)
// with delta = [omega (rad, in O); t (m, in O)] (6).
// d(u, v) / d(unknowns) of point j seen by a camera at X_BC: 2 x (3p - 6 + 6).
Eigen::MatrixXd ProjectionJacobian(const PinholeCamera& camera, const TargetLayout& layout,
                                   const Eigen::Matrix3Xd& points_O, const Pose& X_BO,
                                   const Pose& X_BC, int j);

struct CramerRaoBound {
  Eigen::MatrixXd model_covariance;  // (3p-6) x (3p-6), m^2: the bound on cov(beta_O)
  Eigen::VectorXd model_std;         // sqrt of its diagonal, m
  int num_views = 0;
  int num_measurements = 0;  // visible feature observations used
};

// Every point in front of a camera and inside its image counts as measured with isotropic
// noise pixel_std. Throws std::domain_error if the Fisher information is singular (too few
// or degenerate views).
CramerRaoBound ModelCramerRaoBound(const PinholeCamera& camera, const TargetLayout& layout,
                                   const Eigen::Matrix3Xd& points_O, const Pose& X_BO,
                                   const std::vector<Pose>& X_BC, double pixel_std);

}  // namespace pbvs
