#include "analysis/bundle_adjustment.h"

#include "geometry/so3.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "analysis/cramer_rao.h"

namespace pbvs {
namespace {

constexpr const char* kWhere = "bundle adjustment";

// One found, finite feature: view index, model index and its pixel position.
struct Observation {
  int view = 0;
  int point = 0;
  Vector2 uv_px;
};

// The whitened normal equations at one estimate: H = J^T J / pixel_std^2 (the Fisher
// information), b = J^T r / pixel_std^2, cost = |r|^2 / (2 pixel_std^2), with r the pixel
// residuals (measured - predicted) and J = d(predicted)/d[beta_O; delta].
struct NormalEquations {
  Eigen::MatrixXd H;
  Eigen::VectorXd b;
  double cost = 0.0;
};

void CheckFinitePose(const Pose& X, const std::string& what) {
  CheckRigid(X, std::string(kWhere) + ": " + what);
}

// The retraction whose first order ProjectionJacobian differentiates:
// X_BO * exp(delta), delta = [omega; t] in O.
Pose Retract(const Pose& X_BO, const Eigen::Matrix<double, 6, 1>& delta) {
  const Vector3 omega = delta.head<3>();
  const double angle = omega.norm();
  const Matrix3 R = angle > 0.0 ? Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix()
                                : Matrix3::Identity();
  return X_BO * MakePose(R, delta.tail<3>());
}

// Sum of squared pixel residuals, or false as soon as a point is not in front of its camera
// (then the projection, and so the cost, is undefined). *behind names the first such one.
bool SquaredResidual(const PinholeCamera& camera, const std::vector<Pose>& X_CB,
                     const std::vector<Observation>& observations, const Eigen::Matrix3Xd& points_O,
                     const Pose& X_BO, double* sum, const Observation** behind = nullptr) {
  *sum = 0.0;
  for (const Observation& obs : observations) {
    const Vector3 p_C = X_CB[obs.view] * (X_BO * Vector3(points_O.col(obs.point)));
    if (!(p_C.z() >= PinholeCamera::kMinDepth)) {
      if (behind != nullptr) *behind = &obs;
      return false;
    }
    *sum += (obs.uv_px - camera.Project(p_C)).squaredNorm();
  }
  return true;
}

// Accumulated per measurement, so a run of thousands of views never builds the full
// 2M x (3p) Jacobian. The caller has checked every point is in front of its camera.
NormalEquations Linearize(const PinholeCamera& camera, const TargetLayout& layout,
                          const std::vector<Pose>& X_BC, const std::vector<Pose>& X_CB,
                          const std::vector<Observation>& observations,
                          const Eigen::Matrix3Xd& points_O, const Pose& X_BO, double pixel_std) {
  const int m = layout.num_free() + 6;
  NormalEquations normal;
  normal.H = Eigen::MatrixXd::Zero(m, m);
  normal.b = Eigen::VectorXd::Zero(m);
  double sum = 0.0;
  for (const Observation& obs : observations) {
    const Vector3 p_C = X_CB[obs.view] * (X_BO * Vector3(points_O.col(obs.point)));
    const Vector2 r = obs.uv_px - camera.Project(p_C);
    const Eigen::MatrixXd J =
        ProjectionJacobian(camera, layout, points_O, X_BO, X_BC[obs.view], obs.point);
    normal.H.selfadjointView<Eigen::Lower>().rankUpdate(J.transpose());
    normal.b.noalias() += J.transpose() * r;
    sum += r.squaredNorm();
  }
  const double weight = 1.0 / (pixel_std * pixel_std);
  normal.H = normal.H.selfadjointView<Eigen::Lower>();
  normal.H *= weight;
  normal.b *= weight;
  normal.cost = 0.5 * weight * sum;
  return normal;
}

std::vector<Observation> CollectObservations(const TargetLayout& layout,
                                             const std::vector<View>& views, int* num_views) {
  const int p = layout.num_points();
  std::vector<Observation> observations;
  *num_views = 0;
  for (size_t k = 0; k < views.size(); ++k) {
    const View& view = views[k];
    if (view.uv_px.cols() != p || static_cast<int>(view.found.size()) != p) {
      std::ostringstream msg;
      msg << kWhere << ": view " << k << " (utime " << view.utime << "): expected " << p
          << " pixel positions and " << p << " found flags, received " << view.uv_px.cols()
          << " and " << view.found.size();
      throw std::invalid_argument(msg.str());
    }
    CheckFinitePose(view.X_BE, "view " + std::to_string(k) + " (utime " +
                                   std::to_string(view.utime) + ") X_BE");
    bool seen = false;
    for (int j = 0; j < p; ++j) {
      if (!view.found[j] || !view.uv_px.col(j).allFinite()) continue;
      observations.push_back({static_cast<int>(k), j, view.uv_px.col(j)});
      seen = true;
    }
    *num_views += seen ? 1 : 0;
  }
  return observations;
}

// The (3p - 6) x (3p - 6) model block of H^-1, through the eigen-decomposition so that a
// singular H (some combination of unknowns unobserved) is reported, not inverted.
Eigen::MatrixXd MarginalModelCovariance(const Eigen::MatrixXd& H, int num_free, int num_views) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(H);
  const double smallest = eigen.eigenvalues().minCoeff();
  if (!(smallest > 1e-12 * eigen.eigenvalues().maxCoeff())) {
    std::ostringstream msg;
    msg << kWhere << ": expected views that observe every model coordinate and the target "
        << "pose, received " << num_views << " views whose normal matrix is singular "
        << "(eigenvalues from " << smallest << " to " << eigen.eigenvalues().maxCoeff() << ")";
    throw std::domain_error(msg.str());
  }
  const Eigen::MatrixXd covariance = eigen.eigenvectors() *
                                     eigen.eigenvalues().cwiseInverse().asDiagonal() *
                                     eigen.eigenvectors().transpose();
  return covariance.topLeftCorner(num_free, num_free);
}

}  // namespace

void BundleAdjustmentOptions::Validate() const {
  auto fail = [](const char* field, const char* expected, double received) {
    std::ostringstream msg;
    msg << kWhere << " options: " << field << ": expected " << expected << ", received "
        << received;
    throw std::invalid_argument(msg.str());
  };
  if (max_iterations < 1) fail("max_iterations", "an integer >= 1", max_iterations);
  if (!(gradient_tolerance >= 0.0) || !std::isfinite(gradient_tolerance)) {
    fail("gradient_tolerance", "a finite number >= 0", gradient_tolerance);
  }
  if (!(step_tolerance >= 0.0) || !std::isfinite(step_tolerance)) {
    fail("step_tolerance", "a finite number >= 0", step_tolerance);
  }
  if (!(cost_tolerance >= 0.0) || !std::isfinite(cost_tolerance)) {
    fail("cost_tolerance", "a finite number >= 0", cost_tolerance);
  }
  if (!(initial_lambda > 0.0) || !std::isfinite(initial_lambda)) {
    fail("initial_lambda", "a finite number > 0", initial_lambda);
  }
}

BundleAdjustmentResult AdjustBundle(const PinholeCamera& camera, const TargetLayout& layout,
                                    const Pose& X_EC, const std::vector<View>& views,
                                    const Eigen::Matrix3Xd& initial_points_O,
                                    const Pose& initial_X_BO, double pixel_std,
                                    const BundleAdjustmentOptions& options) {
  options.Validate();
  const int p = layout.num_points();
  const int n = layout.num_free();
  const int m = n + 6;
  if (!(pixel_std > 0.0) || !std::isfinite(pixel_std)) {
    std::ostringstream msg;
    msg << kWhere << ": pixel_std: expected a finite number > 0, received " << pixel_std;
    throw std::invalid_argument(msg.str());
  }
  if (views.empty()) {
    throw std::invalid_argument(std::string(kWhere) +
                                ": expected at least one view, received none");
  }
  if (initial_points_O.cols() != p || !initial_points_O.allFinite()) {
    std::ostringstream msg;
    msg << kWhere << ": initial_points_O: expected " << p << " finite points, received "
        << initial_points_O.cols() << (initial_points_O.allFinite() ? "" : " (not finite)");
    throw std::invalid_argument(msg.str());
  }
  CheckFinitePose(X_EC, "X_EC");
  CheckFinitePose(initial_X_BO, "initial_X_BO");

  BundleAdjustmentResult result;
  const std::vector<Observation> observations =
      CollectObservations(layout, views, &result.num_views);
  result.num_measurements = static_cast<int>(observations.size());
  const int num_residuals = 2 * result.num_measurements;
  if (num_residuals < m) {
    std::ostringstream msg;
    msg << kWhere << ": expected at least " << m << " pixel residuals (" << n
        << " model coordinates and 6 pose coordinates), received " << num_residuals << " from "
        << result.num_measurements << " found features in " << views.size() << " views";
    throw std::invalid_argument(msg.str());
  }

  std::vector<Pose> X_BC, X_CB;
  X_BC.reserve(views.size());
  X_CB.reserve(views.size());
  for (const View& view : views) {
    X_BC.push_back(view.X_BE * X_EC);
    X_CB.push_back(X_BC.back().inverse());
  }

  Eigen::VectorXd beta_O = layout.ModelVectorFromPoints(initial_points_O);
  Eigen::Matrix3Xd points_O = layout.PointsFromModelVector(beta_O);
  Pose X_BO = initial_X_BO;
  double sum = 0.0;
  const Observation* behind = nullptr;
  if (!SquaredResidual(camera, X_CB, observations, points_O, X_BO, &sum, &behind)) {
    std::ostringstream msg;
    msg << kWhere << ": expected every measured point in front of its camera at the start, "
        << "received point label " << layout.labels()[behind->point] << " behind the camera of "
        << "view " << behind->view << " (utime " << views[behind->view].utime << ")";
    throw std::domain_error(msg.str());
  }
  result.initial_rms_px = std::sqrt(sum / num_residuals);

  NormalEquations normal =
      Linearize(camera, layout, X_BC, X_CB, observations, points_O, X_BO, pixel_std);
  // Levenberg-Marquardt with Marquardt's diagonal scaling and Nielsen's damping update.
  double lambda = options.initial_lambda;
  double nu = 2.0;
  int rejected = 0;
  int rejected_behind = 0;
  std::ostringstream why;
  while (true) {
    // Floor the scaling so an unobserved unknown (zero information) cannot divide by zero;
    // such geometry is reported by the covariance below.
    const Eigen::VectorXd D = normal.H.diagonal().cwiseMax(1e-12 * normal.H.diagonal().maxCoeff());
    const double scaled_gradient = (normal.b.array().abs() / D.array().sqrt()).maxCoeff();
    if (scaled_gradient <= options.gradient_tolerance) {
      result.converged = true;
      why << "converged: scaled gradient " << scaled_gradient << " <= gradient_tolerance "
          << options.gradient_tolerance;
      break;
    }
    // The undamped Gauss-Newton step's predicted decrease b^T H^-1 b / 2: once it is
    // negligible no step can do better, and trial steps would only fail on round-off.
    const double newton_decrease = 0.5 * normal.b.dot(normal.H.ldlt().solve(normal.b));
    if (std::isfinite(newton_decrease) && newton_decrease >= 0.0 &&
        newton_decrease <= options.cost_tolerance * normal.cost) {
      result.converged = true;
      why << "converged: the Gauss-Newton step would lower the cost by a fraction "
          << newton_decrease / normal.cost << " <= cost_tolerance " << options.cost_tolerance;
      break;
    }
    if (result.iterations == options.max_iterations) {
      why << "not converged: reached max_iterations " << options.max_iterations
          << " with scaled gradient " << scaled_gradient;
      break;
    }
    ++result.iterations;
    Eigen::MatrixXd A = normal.H;
    A.diagonal() += lambda * D;
    const Eigen::VectorXd dx = A.ldlt().solve(normal.b);
    const double scaled_step = (dx.array().abs() * D.array().sqrt()).maxCoeff();
    if (dx.allFinite() && scaled_step <= options.step_tolerance) {
      result.converged = true;
      why << "converged: scaled step " << scaled_step << " <= step_tolerance "
          << options.step_tolerance;
      break;
    }
    const Eigen::VectorXd trial_beta = beta_O + dx.head(n);
    const Eigen::Matrix3Xd trial_points = layout.PointsFromModelVector(trial_beta);
    const Pose trial_X_BO = Retract(X_BO, dx.tail<6>());
    double trial_sum = 0.0;
    const bool in_front = dx.allFinite() && SquaredResidual(camera, X_CB, observations,
                                                            trial_points, trial_X_BO, &trial_sum);
    const double trial_cost = 0.5 * trial_sum / (pixel_std * pixel_std);
    if (!in_front || !(trial_cost < normal.cost)) {
      // Rejected (a point behind a camera, or a higher cost): shorter, more gradient-like
      // step next.
      ++rejected;
      rejected_behind += in_front ? 0 : 1;
      lambda *= nu;
      nu *= 2.0;
      continue;
    }
    const double predicted = dx.dot(normal.b) - 0.5 * dx.dot(normal.H * dx);
    const double actual = normal.cost - trial_cost;
    const double rho = predicted > 0.0 ? actual / predicted : 0.0;
    lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
    nu = 2.0;
    const double previous_cost = normal.cost;
    beta_O = trial_beta;
    points_O = trial_points;
    X_BO = trial_X_BO;
    normal = Linearize(camera, layout, X_BC, X_CB, observations, points_O, X_BO, pixel_std);
    if (actual <= options.cost_tolerance * previous_cost) {
      result.converged = true;
      why << "converged: relative cost decrease " << actual / previous_cost << " <= cost_tolerance "
          << options.cost_tolerance;
      break;
    }
  }
  why << " after " << result.iterations << " iterations (" << rejected << " steps rejected, "
      << rejected_behind << " of them with a point behind a camera)";
  result.termination = why.str();
  result.beta_O = beta_O;
  result.points_O = points_O;
  result.X_BO = X_BO;
  result.rms_px = std::sqrt(2.0 * normal.cost * pixel_std * pixel_std / num_residuals);
  result.model_covariance = MarginalModelCovariance(normal.H, n, result.num_views);
  result.model_covariance = 0.5 * (result.model_covariance + result.model_covariance.transpose());
  result.model_std = result.model_covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  return result;
}

Pose InitialTargetPose(const View& start_view, const Pose& X_EO) { return start_view.X_BE * X_EO; }

}  // namespace pbvs
