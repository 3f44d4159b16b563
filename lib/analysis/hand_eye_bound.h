#pragma once
// Hand-eye observability from the servo target (docs/decoupled_ekf.md, "Hand-eye
// observability"): the Fisher information of every image measurement of a static target when
// the camera's pose on the flange, X_EC, is unknown as well as the model beta_O and the
// target's pose X_BO, the flange poses X_BE coming from the encoders. 3p - 6 + 6 + 6 unknowns
// (21 for the paper's 5 points). Some excitations leave combinations of them unobserved (a
// cone about the line of sight at constant distance trades X_EC's translation along the
// optical axis with the model's scale), so the analysis reports the rank of the information
// and its null directions in words instead of failing on a singular matrix; when it is full
// rank it also gives the Cramér-Rao bound on X_EC and on the model.
//
// Unknowns, in this order everywhere (the information, the covariance, the directions):
//   beta_O (3p - 6, eq. 15 order, m),
//   X_BO * exp(delta_BO), delta_BO = [omega (rad); t (m)] in O (as analysis/cramer_rao.h),
//   X_EC * exp(delta_EC), delta_EC = [omega (rad); t (m)] in C (x right, y down, z optical axis).
// exp([omega; t]) is the retraction of analysis/bundle_adjustment.cpp: rotation by the angle
// vector omega, then translation t, both in the perturbed frame.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "camera/pinhole_camera.h"
#include "geometry/pose.h"
#include "target/target_layout.h"

namespace pbvs {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

// d(u, v) / d[beta_O; delta_BO; delta_EC] of point j seen by a camera at X_BC = X_BE * X_EC:
// 2 x (3p - 6 + 12). The first 3p - 6 + 6 columns are ProjectionJacobian's; the last six move
// the camera by its own perturbation, p_C -> exp(-delta_EC) p_C = p_C - omega x p_C - t.
Eigen::MatrixXd HandEyeProjectionJacobian(const PinholeCamera& camera, const TargetLayout& layout,
                                          const Eigen::Matrix3Xd& points_O, const Pose& X_BO,
                                          const Pose& X_BC, int j);

// A Gaussian prior on X_EC, e.g. its config value: the residual is the perturbation that
// takes X_EC to the prior, e = [Log(R_prior^T R_EC); R_prior^T (p_EC - p_prior)] (rad, m, in
// the prior's C), each axis weighted by 1 / std^2. A std of +inf leaves that axis free, so a
// caller can hold only the gauge it cannot observe (the translation along the optical axis).
struct HandEyePrior {
  Pose X_EC = Pose::Identity();
  Vector3 rotation_std = Vector3::Constant(0.0);     // rad per axis of C, in (0, +inf]
  Vector3 translation_std = Vector3::Constant(0.0);  // m per axis of C, in (0, +inf]
  // Throws std::invalid_argument "<what>.FIELD: expected X, received Y".
  void Validate(const std::string& what) const;
  // 1 / std^2 per axis of e, [rotation; translation] (0 for an infinite std).
  Vector6 Weights() const;
};

// The prior's residual e at X_EC and its Jacobian d e / d delta_EC (6 x 6, exact:
// blockdiag(J_r^-1(e_omega), R_prior^T R_EC)).
Vector6 HandEyePriorResidual(const HandEyePrior& prior, const Pose& X_EC, Matrix6* jacobian);

// One length of the target known to std (m): |p_a - p_b| of two model points (layout order).
struct KnownDistance {
  int point_a = 0;
  int point_b = 0;
  double std = 0.0;  // m, > 0
};

// A combination of unknowns the information does not see: moving them together by
// `direction` (m and rad, the order above) leaves every image unchanged to first order.
struct NullDirection {
  Eigen::VectorXd direction;  // 1 at `pivot`, 0 at the other directions' pivots
  int pivot = 0;              // the unknown it is normalised on (X_EC's when it can be)
  // "X_EC.t_z[C] +1, X1 -0.253, ..., X_BO.t_x[O] +0.11": the pivot, then every unknown that
  // weighs at least 2 % of it in the scaled coordinates, largest first.
  std::string description;
};

// The rank and, when full, the inverse of an information matrix over the unknowns above.
struct InformationAnalysis {
  int num_unknowns = 0;
  int rank = 0;
  bool full_rank() const { return rank == num_unknowns; }
  // Ascending eigenvalues of the scaled information S H S, S = diag(H)^-1/2, over its largest:
  // scale-free (metres and radians weigh alike). rank counts those above the tolerance.
  Eigen::VectorXd relative_eigenvalues;
  std::vector<NullDirection> null_directions;  // num_unknowns - rank of them
  // Full rank only (else empty): H^-1.
  Eigen::MatrixXd covariance;
};

// Default rank tolerance (relative eigenvalue of the scaled information). Below it a
// direction's std would be more than 1e5 times what it is with the other unknowns known: not
// estimable in practice, and an exact gauge (round-off, ~1e-16) is far below it.
inline constexpr double kDefaultRankTolerance = 1e-10;

// Eigen-decomposes the scaled information, counts its rank, spans the null space by
// directions normalised on one unknown each (preferring X_EC's, then X_BO's) and, when full
// rank, inverts it. `names` label the unknowns (HandEyeUnknownNames). Never throws on a
// singular H (that is what it reports); throws std::invalid_argument for a non-square,
// non-finite H or names of the wrong count.
InformationAnalysis AnalyseInformation(const Eigen::MatrixXd& H,
                                       const std::vector<std::string>& names,
                                       double rank_tolerance = kDefaultRankTolerance);

// "X1", ..., then "X_BO.omega_x[O]", ..., "X_BO.t_z[O]", then "X_EC.omega_x[C]", ...,
// "X_EC.t_z[C]": n + 12 names in the order above.
std::vector<std::string> HandEyeUnknownNames(const TargetLayout& layout);

struct HandEyeBoundOptions {
  double pixel_std = 0.5;  // px, isotropic noise of each image coordinate, > 0
  double rank_tolerance = kDefaultRankTolerance;  // (0, 1)
  std::vector<KnownDistance> known_distances;     // lengths of the target known beforehand
  std::optional<HandEyePrior> hand_eye_prior;     // information on X_EC beforehand
  // Throws std::invalid_argument "hand-eye bound options: FIELD: expected X, received Y".
  void Validate(int num_points) const;
};

struct HandEyeBound {
  InformationAnalysis analysis;  // rank, null directions, and the covariance when full rank
  Eigen::MatrixXd information;   // (n + 12)^2, in the order above
  // Full rank only (else empty / NaN): the bound's std of the model (m, n), of X_EC's
  // translation (m, along x_C, y_C, z_C) and rotation (rad, about them), and X_EC's 6 x 6
  // covariance [omega; t].
  Eigen::VectorXd model_std;
  Vector3 X_EC_translation_std = Vector3::Constant(std::numeric_limits<double>::quiet_NaN());
  Vector3 X_EC_rotation_std = Vector3::Constant(std::numeric_limits<double>::quiet_NaN());
  Matrix6 X_EC_covariance = Matrix6::Constant(std::numeric_limits<double>::quiet_NaN());
  int num_views = 0;         // views that saw at least one point
  int num_measurements = 0;  // points seen (in front and inside the image), two coordinates each
};

// The information of the views X_BE (the encoders' flange poses, one per view) of the target
// points_O at X_BO through the camera X_EC, every point in front of its camera and inside the
// image measured, plus the known distances and the prior. Throws std::invalid_argument for
// invalid options or non-finite poses; never for a singular information.
HandEyeBound HandEyeCramerRaoBound(const PinholeCamera& camera, const TargetLayout& layout,
                                   const Eigen::Matrix3Xd& points_O, const Pose& X_BO,
                                   const Pose& X_EC, const std::vector<Pose>& X_BE,
                                   const HandEyeBoundOptions& options = {});

}  // namespace pbvs
