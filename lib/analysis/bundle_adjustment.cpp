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
  double cost = 0.0;        // the prior's included
  double pixel_cost = 0.0;  // the pixels' alone
};

// What the adjustment moves: the model, the target pose and (estimate_hand_eye) the camera
// on the flange.
struct Estimate {
  Eigen::VectorXd beta_O;
  Eigen::Matrix3Xd points_O;
  Pose X_BO = Pose::Identity();
  Pose X_EC = Pose::Identity();
};

// Every view's camera X_BC = X_BE * X_EC and its inverse, at one X_EC.
struct CameraPoses {
  std::vector<Pose> X_BC, X_CB;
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

CameraPoses MakeCameraPoses(const std::vector<View>& views, const Pose& X_EC) {
  CameraPoses cameras;
  cameras.X_BC.reserve(views.size());
  cameras.X_CB.reserve(views.size());
  for (const View& view : views) {
    cameras.X_BC.push_back(view.X_BE * X_EC);
    cameras.X_CB.push_back(cameras.X_BC.back().inverse());
  }
  return cameras;
}

// The prior's cost e^T W e / 2 at X_EC (0 without one).
double PriorCost(const std::optional<HandEyePrior>& prior, const Pose& X_EC) {
  if (!prior) return 0.0;
  const Vector6 e = HandEyePriorResidual(*prior, X_EC, nullptr);
  return 0.5 * e.dot(prior->Weights().asDiagonal() * e);
}

// Sum of squared pixel residuals, or false as soon as a point is not in front of its camera
// (then the projection, and so the cost, is undefined). *behind names the first such one.
bool SquaredResidual(const PinholeCamera& camera, const std::vector<Observation>& observations,
                     const Estimate& x, const CameraPoses& cameras, double* sum,
                     const Observation** behind = nullptr) {
  *sum = 0.0;
  for (const Observation& obs : observations) {
    const Vector3 p_C = cameras.X_CB[obs.view] * (x.X_BO * Vector3(x.points_O.col(obs.point)));
    if (!(p_C.z() >= PinholeCamera::kMinDepth)) {
      if (behind != nullptr) *behind = &obs;
      return false;
    }
    *sum += (obs.uv_px - camera.Project(p_C)).squaredNorm();
  }
  return true;
}

// Accumulated per measurement, so a run of thousands of views never builds the full
// 2M x (3p) Jacobian. The caller has checked every point is in front of its camera. With
// hand_eye the X_EC columns (HandEyeProjectionJacobian) and the prior's residual are added.
NormalEquations Linearize(const PinholeCamera& camera, const TargetLayout& layout,
                          const std::vector<Observation>& observations, const Estimate& x,
                          const CameraPoses& cameras, double pixel_std, bool hand_eye,
                          const std::optional<HandEyePrior>& prior) {
  const int m = layout.num_free() + (hand_eye ? 12 : 6);
  NormalEquations normal;
  normal.H = Eigen::MatrixXd::Zero(m, m);
  normal.b = Eigen::VectorXd::Zero(m);
  double sum = 0.0;
  for (const Observation& obs : observations) {
    const Vector3 p_C = cameras.X_CB[obs.view] * (x.X_BO * Vector3(x.points_O.col(obs.point)));
    const Vector2 r = obs.uv_px - camera.Project(p_C);
    const Pose& X_BC = cameras.X_BC[obs.view];
    const Eigen::MatrixXd J =
        hand_eye ? HandEyeProjectionJacobian(camera, layout, x.points_O, x.X_BO, X_BC, obs.point)
                 : ProjectionJacobian(camera, layout, x.points_O, x.X_BO, X_BC, obs.point);
    normal.H.selfadjointView<Eigen::Lower>().rankUpdate(J.transpose());
    normal.b.noalias() += J.transpose() * r;
    sum += r.squaredNorm();
  }
  const double weight = 1.0 / (pixel_std * pixel_std);
  normal.H = normal.H.selfadjointView<Eigen::Lower>();
  normal.H *= weight;
  normal.b *= weight;
  normal.cost = 0.5 * weight * sum;
  normal.pixel_cost = normal.cost;
  if (hand_eye && prior) {
    // Residual 0 - e(X_EC), so b gains -J^T W e.
    Matrix6 J;
    const Vector6 e = HandEyePriorResidual(*prior, x.X_EC, &J);
    const Vector6 w = prior->Weights();
    normal.H.bottomRightCorner<6, 6>() += J.transpose() * w.asDiagonal() * J;
    normal.b.tail<6>() -= J.transpose() * w.cwiseProduct(e);
    normal.cost += 0.5 * e.dot(w.cwiseProduct(e));
  }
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
  if (!(rank_tolerance > 0.0 && rank_tolerance < 1.0)) {
    fail("rank_tolerance", "a number in (0, 1)", rank_tolerance);
  }
  if (hand_eye_prior) {
    if (!estimate_hand_eye) {
      throw std::invalid_argument(std::string(kWhere) +
                                  " options: hand_eye_prior: expected none without "
                                  "estimate_hand_eye (X_EC is then fixed), received one");
    }
    hand_eye_prior->Validate(std::string(kWhere) + " options: hand_eye_prior");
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
  const bool hand_eye = options.estimate_hand_eye;
  const std::optional<HandEyePrior>& prior = options.hand_eye_prior;
  const int m = n + (hand_eye ? 12 : 6);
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
  result.num_unknowns = m;
  const std::vector<Observation> observations =
      CollectObservations(layout, views, &result.num_views);
  result.num_measurements = static_cast<int>(observations.size());
  const int num_residuals = 2 * result.num_measurements;
  // The prior's finite axes are residuals too.
  const int num_prior_axes =
      prior ? static_cast<int>((prior->Weights().array() > 0.0).count()) : 0;
  if (num_residuals + num_prior_axes < m) {
    std::ostringstream msg;
    msg << kWhere << ": expected at least " << m - num_prior_axes << " pixel residuals (" << n
        << " model coordinates" << (hand_eye ? ", 6 pose and 6 hand-eye coordinates" : " and 6 "
                                                                                      "pose coordinates");
    if (num_prior_axes > 0) msg << ", less " << num_prior_axes << " held by the prior";
    msg << "), received " << num_residuals << " from " << result.num_measurements
        << " found features in " << views.size() << " views";
    throw std::invalid_argument(msg.str());
  }

  const Eigen::VectorXd initial_beta = layout.ModelVectorFromPoints(initial_points_O);
  Estimate x{initial_beta, layout.PointsFromModelVector(initial_beta), initial_X_BO, X_EC};
  CameraPoses cameras = MakeCameraPoses(views, X_EC);
  double sum = 0.0;
  const Observation* behind = nullptr;
  if (!SquaredResidual(camera, observations, x, cameras, &sum, &behind)) {
    std::ostringstream msg;
    msg << kWhere << ": expected every measured point in front of its camera at the start, "
        << "received point label " << layout.labels()[behind->point] << " behind the camera of "
        << "view " << behind->view << " (utime " << views[behind->view].utime << ")";
    throw std::domain_error(msg.str());
  }
  result.initial_rms_px = std::sqrt(sum / num_residuals);

  NormalEquations normal =
      Linearize(camera, layout, observations, x, cameras, pixel_std, hand_eye, prior);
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
    const Eigen::VectorXd trial_beta = x.beta_O + dx.head(n);
    Estimate trial{trial_beta, layout.PointsFromModelVector(trial_beta),
                   Retract(x.X_BO, dx.segment<6>(n)),
                   hand_eye ? Retract(x.X_EC, dx.tail<6>()) : x.X_EC};
    // The cameras move only with X_EC.
    CameraPoses trial_cameras;
    if (hand_eye) trial_cameras = MakeCameraPoses(views, trial.X_EC);
    const CameraPoses& cameras_at_trial = hand_eye ? trial_cameras : cameras;
    double trial_sum = 0.0;
    const bool in_front = dx.allFinite() &&
                          SquaredResidual(camera, observations, trial, cameras_at_trial, &trial_sum);
    const double trial_cost =
        0.5 * trial_sum / (pixel_std * pixel_std) + (hand_eye ? PriorCost(prior, trial.X_EC) : 0.0);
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
    x = std::move(trial);
    if (hand_eye) cameras = std::move(trial_cameras);
    normal = Linearize(camera, layout, observations, x, cameras, pixel_std, hand_eye, prior);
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
  result.beta_O = x.beta_O;
  result.points_O = x.points_O;
  result.X_BO = x.X_BO;
  result.X_EC = x.X_EC;
  result.rms_px = std::sqrt(2.0 * normal.pixel_cost * pixel_std * pixel_std / num_residuals);
  if (!hand_eye) {
    // The model-only call keeps its contract: a singular normal matrix is an error.
    result.model_covariance = MarginalModelCovariance(normal.H, n, result.num_views);
    result.information_rank = m;
  } else {
    // Reported, not thrown: an online caller keeps collecting views until it is full rank.
    InformationAnalysis analysis =
        AnalyseInformation(normal.H, HandEyeUnknownNames(layout), options.rank_tolerance);
    result.information_rank = analysis.rank;
    result.null_directions = std::move(analysis.null_directions);
    if (!analysis.full_rank()) return result;
    result.model_covariance = analysis.covariance.topLeftCorner(n, n);
    result.X_EC_covariance = analysis.covariance.bottomRightCorner<6, 6>();
    result.X_EC_rotation_std = result.X_EC_covariance.diagonal().head<3>().cwiseMax(0.0).cwiseSqrt();
    result.X_EC_translation_std =
        result.X_EC_covariance.diagonal().tail<3>().cwiseMax(0.0).cwiseSqrt();
  }
  result.model_covariance = 0.5 * (result.model_covariance + result.model_covariance.transpose());
  result.model_std = result.model_covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  return result;
}

Pose InitialTargetPose(const View& start_view, const Pose& X_EO) { return start_view.X_BE * X_EO; }

}  // namespace pbvs
