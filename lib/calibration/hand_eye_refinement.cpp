#include "calibration/hand_eye_refinement.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "geometry/so3.h"

namespace pbvs {
namespace {

constexpr const char* kWhere = "hand-eye refinement";
constexpr int kUnknowns = 12;  // [delta_EC; delta_BO]

using Matrix12 = Eigen::Matrix<double, kUnknowns, kUnknowns>;
using Vector12 = Eigen::Matrix<double, kUnknowns, 1>;

// The sum of squared residuals, or false as soon as a point is behind its camera (the cost
// is then undefined).
bool SquaredResidual(const PinholeCamera& camera, const Eigen::Matrix3Xd& points_O,
                     const std::vector<HandEyeView>& views, const Pose& X_EC, const Pose& X_BO,
                     double* sum) {
  *sum = 0.0;
  const Pose X_CE = X_EC.inverse();
  for (const HandEyeView& view : views) {
    const Pose X_CO = X_CE * view.X_BE.inverse() * X_BO;
    for (int k = 0; k < points_O.cols(); ++k) {
      const Vector3 p_C = X_CO * Vector3(points_O.col(k));
      if (!(p_C.z() >= PinholeCamera::kMinDepth)) return false;
      *sum += (view.uv_px[static_cast<size_t>(k)] - camera.Project(p_C)).squaredNorm();
    }
  }
  return true;
}

// H = J^T J and b = J^T r of the unweighted pixel residuals r = uv - predicted, J the
// Jacobian of the prediction (so the Gauss-Newton step is H^-1 b).
void Linearize(const PinholeCamera& camera, const Eigen::Matrix3Xd& points_O,
               const std::vector<HandEyeView>& views, const Pose& X_EC, const Pose& X_BO,
               Matrix12* H, Vector12* b, double* sum) {
  H->setZero();
  b->setZero();
  *sum = 0.0;
  Eigen::Matrix<double, 2, kUnknowns> J;
  for (const HandEyeView& view : views) {
    for (int k = 0; k < points_O.cols(); ++k) {
      const Vector2 r = view.uv_px[static_cast<size_t>(k)] -
                        PredictHandEyePixel(camera, view.X_BE, X_EC, X_BO, points_O.col(k), &J);
      H->noalias() += J.transpose() * J;
      b->noalias() += J.transpose() * r;
      *sum += r.squaredNorm();
    }
  }
}

void Fail(const char* field, const std::string& expected, double received) {
  std::ostringstream msg;
  msg << kWhere << " options: " << field << ": expected " << expected << ", received " << received;
  throw std::invalid_argument(msg.str());
}

void CheckInput(const Eigen::Matrix3Xd& points_O, const std::vector<HandEyeView>& views,
                const Pose& initial_X_EC, const Pose& initial_X_BO) {
  if (views.empty()) {
    throw std::invalid_argument(std::string(kWhere) + ": expected at least one view, received none");
  }
  if (points_O.cols() < 1 || !points_O.allFinite()) {
    throw std::invalid_argument(std::string(kWhere) +
                                ": points_O: expected at least one finite board point, received " +
                                std::to_string(points_O.cols()) +
                                (points_O.allFinite() ? "" : " (not finite)"));
  }
  for (size_t i = 0; i < views.size(); ++i) {
    const std::string which = std::string(kWhere) + ": view " + std::to_string(i);
    CheckRigid(views[i].X_BE, which + " X_BE");
    if (static_cast<Eigen::Index>(views[i].uv_px.size()) != points_O.cols()) {
      throw std::invalid_argument(which + ": expected " + std::to_string(points_O.cols()) +
                                  " board points, received " +
                                  std::to_string(views[i].uv_px.size()));
    }
    for (const Vector2& uv : views[i].uv_px) {
      if (!uv.allFinite()) {
        throw std::invalid_argument(which + ": expected finite pixel positions, received NaN or infinity");
      }
    }
  }
  const int residuals = 2 * static_cast<int>(points_O.cols() * static_cast<Eigen::Index>(views.size()));
  if (residuals < kUnknowns) {
    throw std::invalid_argument(std::string(kWhere) + ": expected at least 12 pixel residuals " +
                                "(X_EC and X_BO), received " + std::to_string(residuals));
  }
  CheckRigid(initial_X_EC, std::string(kWhere) + ": initial X_EC");
  CheckRigid(initial_X_BO, std::string(kWhere) + ": initial X_BO");
}

}  // namespace

void HandEyeRefinementOptions::Validate() const {
  if (max_iterations < 1) Fail("max_iterations", "an integer >= 1", max_iterations);
  const auto non_negative = [](double v, const char* field) {
    if (!(v >= 0.0) || !std::isfinite(v)) Fail(field, "a finite number >= 0", v);
  };
  non_negative(gradient_tolerance, "gradient_tolerance");
  non_negative(step_tolerance, "step_tolerance");
  non_negative(cost_tolerance, "cost_tolerance");
  non_negative(pixel_std, "pixel_std (px; 0 to estimate it)");
  if (!(initial_lambda > 0.0) || !std::isfinite(initial_lambda)) {
    Fail("initial_lambda", "a finite number > 0", initial_lambda);
  }
}

Pose PerturbHandEyePose(const Pose& X, const HandEyeDelta& delta) {
  const Vector3 omega = delta.head<3>();
  const double angle = omega.norm();
  const Matrix3 Exp = angle > 0.0 ? Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix()
                                  : Matrix3::Identity();
  return MakePose(X.linear() * Exp, X.translation() + X.linear() * delta.tail<3>());
}

Vector2 PredictHandEyePixel(const PinholeCamera& camera, const Pose& X_BE, const Pose& X_EC,
                            const Pose& X_BO, const Vector3& p_O,
                            Eigen::Matrix<double, 2, 12>* jacobian) {
  const Pose X_CO = X_EC.inverse() * X_BE.inverse() * X_BO;
  const Vector3 p_C = X_CO * p_O;
  const Vector2 uv = camera.Project(p_C);
  if (jacobian != nullptr) {
    const Eigen::Matrix<double, 2, 3> P = camera.ProjectJacobian(p_C);
    // X_EC (+) d: p_C = Exp(-omega) (p_C - t) ~ p_C + [p_C]x omega - t.
    jacobian->block<2, 3>(0, 0) = P * Skew(p_C);
    jacobian->block<2, 3>(0, 3) = -P;
    // X_BO (+) d: p_O -> Exp(omega) p_O + t ~ p_O - [p_O]x omega + t, carried by R_CO.
    const Eigen::Matrix<double, 2, 3> PR = P * X_CO.linear();
    jacobian->block<2, 3>(0, 6) = -PR * Skew(p_O);
    jacobian->block<2, 3>(0, 9) = PR;
  }
  return uv;
}

HandEyeRefinement RefineHandEye(const CameraIntrinsics& intrinsics,
                                const Eigen::Matrix3Xd& points_O,
                                const std::vector<HandEyeView>& views, const Pose& initial_X_EC,
                                const Pose& initial_X_BO,
                                const HandEyeRefinementOptions& options) {
  options.Validate();
  const PinholeCamera camera(intrinsics);
  CheckInput(points_O, views, initial_X_EC, initial_X_BO);
  HandEyeRefinement result;
  result.num_points = static_cast<int>(points_O.cols() * static_cast<Eigen::Index>(views.size()));
  const int num_residuals = 2 * result.num_points;
  Pose X_EC = initial_X_EC, X_BO = initial_X_BO;
  double sum = 0.0;
  if (!SquaredResidual(camera, points_O, views, X_EC, X_BO, &sum)) {
    throw std::domain_error(std::string(kWhere) +
                            ": expected every board point in front of its camera at the start, "
                            "received one behind: the AX = XB start is far off");
  }
  result.initial_rms_px = std::sqrt(sum / num_residuals);

  // Levenberg-Marquardt with Marquardt's diagonal scaling and Nielsen's damping update, as
  // in analysis/bundle_adjustment.cpp; 12 unknowns, so dense.
  Matrix12 H;
  Vector12 b;
  Linearize(camera, points_O, views, X_EC, X_BO, &H, &b, &sum);
  double lambda = options.initial_lambda, nu = 2.0;
  int rejected = 0;
  std::ostringstream why;
  while (true) {
    const Vector12 D = H.diagonal().cwiseMax(1e-12 * H.diagonal().maxCoeff());
    const double scaled_gradient = (b.array().abs() / D.array().sqrt()).maxCoeff();
    if (scaled_gradient <= options.gradient_tolerance) {
      result.converged = true;
      why << "converged: scaled gradient " << scaled_gradient << " <= " << options.gradient_tolerance;
      break;
    }
    if (result.iterations == options.max_iterations) {
      why << "not converged: max_iterations " << options.max_iterations << " reached, scaled gradient "
          << scaled_gradient;
      break;
    }
    ++result.iterations;
    Matrix12 A = H;
    A.diagonal() += lambda * D;
    const Vector12 dx = A.ldlt().solve(b);
    const double scaled_step = (dx.array().abs() * D.array().sqrt()).maxCoeff();
    if (dx.allFinite() && scaled_step <= options.step_tolerance) {
      result.converged = true;
      why << "converged: scaled step " << scaled_step << " <= " << options.step_tolerance;
      break;
    }
    const Pose trial_X_EC = PerturbHandEyePose(X_EC, dx.head<6>());
    const Pose trial_X_BO = PerturbHandEyePose(X_BO, dx.tail<6>());
    double trial_sum = 0.0;
    const bool in_front =
        dx.allFinite() && SquaredResidual(camera, points_O, views, trial_X_EC, trial_X_BO, &trial_sum);
    if (!in_front || !(trial_sum < sum)) {
      ++rejected;
      lambda *= nu;
      nu *= 2.0;
      continue;
    }
    // Costs as |r|^2 / 2: the model's predicted decrease is dx^T b - dx^T H dx / 2.
    const double predicted = dx.dot(b) - 0.5 * dx.dot(H * dx);
    const double actual = 0.5 * (sum - trial_sum);
    const double rho = predicted > 0.0 ? actual / predicted : 0.0;
    lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
    nu = 2.0;
    const double previous = sum;
    X_EC = trial_X_EC;
    X_BO = trial_X_BO;
    Linearize(camera, points_O, views, X_EC, X_BO, &H, &b, &sum);
    if (previous - sum <= options.cost_tolerance * previous) {
      result.converged = true;
      why << "converged: relative cost decrease " << (previous - sum) / previous << " <= "
          << options.cost_tolerance;
      break;
    }
  }
  why << " after " << result.iterations << " iterations (" << rejected << " rejected)";
  result.termination = why.str();
  result.X_EC = X_EC;
  result.X_BO = X_BO;
  result.rms_px = std::sqrt(sum / num_residuals);
  for (const HandEyeView& view : views) {
    double view_sum = 0.0;
    SquaredResidual(camera, points_O, {view}, X_EC, X_BO, &view_sum);
    result.view_rms_px.push_back(std::sqrt(view_sum / (2.0 * static_cast<double>(points_O.cols()))));
  }

  // The covariance: sigma^2 H^-1, through the eigen-decomposition so that a direction the
  // views do not observe is reported, not inverted.
  const Eigen::SelfAdjointEigenSolver<Matrix12> eigen(H);
  const double smallest = eigen.eigenvalues().minCoeff(), largest = eigen.eigenvalues().maxCoeff();
  if (!(smallest > 1e-12 * largest)) {
    std::ostringstream msg;
    msg << kWhere << ": expected views that determine X_EC and the board's pose, received "
        << views.size() << " views whose normal matrix is singular (eigenvalues from " << smallest
        << " to " << largest << ")";
    throw std::domain_error(msg.str());
  }
  const int dof = num_residuals - kUnknowns;
  result.pixel_std = options.pixel_std > 0.0 ? options.pixel_std
                                             : (dof > 0 ? std::sqrt(sum / dof) : 0.0);
  const Matrix12 H_inv = eigen.eigenvectors() * eigen.eigenvalues().cwiseInverse().asDiagonal() *
                         eigen.eigenvectors().transpose();
  // delta_EC is in C: the same error about and along E's axes is R_EC times it.
  HandEyeMatrix6 T = HandEyeMatrix6::Zero();
  T.topLeftCorner<3, 3>() = X_EC.linear();
  T.bottomRightCorner<3, 3>() = X_EC.linear();
  result.X_EC_covariance = result.pixel_std * result.pixel_std * T * H_inv.topLeftCorner<6, 6>() *
                           T.transpose();
  result.X_EC_covariance = 0.5 * (result.X_EC_covariance + result.X_EC_covariance.transpose());
  const HandEyeDelta variance = result.X_EC_covariance.diagonal().cwiseMax(0.0);
  result.angle_std = variance.head<3>().cwiseSqrt();
  result.position_std = variance.tail<3>().cwiseSqrt();
  result.angle_std_norm = std::sqrt(variance.head<3>().sum());
  result.position_std_norm = std::sqrt(variance.tail<3>().sum());
  return result;
}

}  // namespace pbvs
