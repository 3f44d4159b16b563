#include "estimator_node/hand_eye_refiner.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "analysis/bundle_adjustment.h"
#include "config/option_checks.h"
#include "geometry/so3.h"

namespace pbvs {
namespace {

constexpr double kMm = 1e3;
constexpr double kDeg = 180.0 / M_PI;

// The project's options check, every field named under hand_eye. (config/option_checks.h).
void Require(bool ok, const char* field, const char* expected, double received) {
  RequireOption(ok, std::string("hand_eye.") + field, expected, received);
}

bool Positive(double x) { return std::isfinite(x) && x > 0.0; }

std::string Figures(const Vector3& v, double unit, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << "[" << unit * v.x() << ", " << unit * v.y()
      << ", " << unit * v.z() << "]";
  return out.str();
}

}  // namespace

void HandEyeRefinerOptions::Validate() const {
  Require(Positive(view_interval_s), "view_interval_s", "a number > 0 s", view_interval_s);
  Require(std::isfinite(min_view_translation) && min_view_translation >= 0.0,
          "min_view_translation", "a number >= 0 m", min_view_translation);
  Require(std::isfinite(min_view_rotation) && min_view_rotation >= 0.0, "min_view_rotation",
          "a number >= 0 rad", min_view_rotation);
  Require(min_views >= 2, "min_views", "an integer >= 2", min_views);
  Require(max_views >= min_views, "max_views", "an integer >= min_views", max_views);
  Require(Positive(refine_interval_s), "refine_interval_s", "a number > 0 s", refine_interval_s);
  Require(max_iterations >= 1, "max_iterations", "an integer >= 1", max_iterations);
  Require(Positive(prior_translation_std), "prior_translation_std", "a number > 0 m",
          prior_translation_std);
  Require(Positive(prior_rotation_std), "prior_rotation_std", "a number > 0 rad",
          prior_rotation_std);
  Require(Positive(trusted_translation_std), "trusted_translation_std", "a number > 0 m",
          trusted_translation_std);
  Require(Positive(trusted_rotation_std), "trusted_rotation_std", "a number > 0 rad",
          trusted_rotation_std);
  Require(std::isfinite(max_rms_ratio) && max_rms_ratio >= 1.0, "max_rms_ratio", "a number >= 1",
          max_rms_ratio);
}

HandEyeRefiner::HandEyeRefiner(const PinholeCamera& camera, const TargetLayout& layout,
                               const Pose& X_EC_config, double pixel_std,
                               const HandEyeRefinerOptions& options)
    : camera_(camera), layout_(layout), X_EC_config_(X_EC_config), pixel_std_(pixel_std),
      options_(options), interval_s_(options.view_interval_s) {
  options_.Validate();
  Require(Positive(pixel_std), "pixel_std", "a number > 0 px", pixel_std);
  CheckRigid(X_EC_config, "hand_eye X_EC (camera.yaml)");
}

void HandEyeRefiner::Clear() {
  views_.clear();
  view_covariances_.clear();
  interval_s_ = options_.view_interval_s;
  last_kept_utime_ = 0;
  last_refine_utime_ = 0;
}

void HandEyeRefiner::AddView(const View& view, const Matrix6& flange_pose_covariance) {
  if (!options_.enabled) return;
  if (!views_.empty() && view.utime <= views_.back().utime) return;
  if (!views_.empty() && 1e-6 * static_cast<double>(view.utime - last_kept_utime_) < interval_s_) {
    return;
  }
  if (!views_.empty()) {
    const Pose X_EkeptE = views_.back().X_BE.inverse(Eigen::Isometry) * view.X_BE;
    if (X_EkeptE.translation().norm() < options_.min_view_translation &&
        Eigen::AngleAxisd(X_EkeptE.linear()).angle() < options_.min_view_rotation) {
      return;  // the arm has not moved: no new geometry
    }
  }
  views_.push_back(view);
  view_covariances_.push_back(flange_pose_covariance.allFinite() ? flange_pose_covariance
                                                                 : Matrix6::Zero());
  last_kept_utime_ = view.utime;
  if (static_cast<int>(views_.size()) > options_.max_views) {
    // Keep every second view (the first and the newest among them): the whole span stays,
    // evenly, at twice the spacing.
    std::vector<View> thinned;
    std::vector<Matrix6> thinned_covariances;
    thinned.reserve(views_.size() / 2 + 1);
    for (size_t i = views_.size() % 2 == 0 ? 1 : 0; i < views_.size(); i += 2) {
      thinned.push_back(views_[i]);
      thinned_covariances.push_back(view_covariances_[i]);
    }
    views_ = std::move(thinned);
    view_covariances_ = std::move(thinned_covariances);
    interval_s_ *= 2.0;
  }
}

std::optional<Matrix6> HandEyeRefiner::CovarianceWithPoseNoise(
    const BundleAdjustmentResult& result, double fit_sigma, const HandEyePrior& prior) const {
  const int n = layout_.num_free();
  const int m = n + 12;
  const int p = layout_.num_points();
  // The flange perturbation in C's terms: X_BE exp(d_E) X_EC = X_BE X_EC exp(A d_E) with
  // omega_C = R_CE omega_E, t_C = R_CE (t_E + omega_E x p_EC).
  const Matrix3 R_CE = result.X_EC.linear().transpose();
  Matrix6 A = Matrix6::Zero();
  A.topLeftCorner<3, 3>() = R_CE;
  A.bottomLeftCorner<3, 3>() = -R_CE * Skew(result.X_EC.translation());
  A.bottomRightCorner<3, 3>() = R_CE;
  // First pass: the pose noise's share of the residuals, so that the pixels' own is not
  // counted twice (the fit's sigma holds both).
  struct ViewTerms {
    Eigen::MatrixXd J, G;
  };
  std::vector<ViewTerms> terms(views_.size());
  double pose_variance_sum = 0.0;
  int coordinates = 0;
  for (size_t k = 0; k < views_.size(); ++k) {
    const View& view = views_[k];
    const Pose X_BC = view.X_BE * result.X_EC;
    std::vector<int> seen;
    for (int j = 0; j < p; ++j) {
      if (view.found[j] && view.uv_px.col(j).allFinite()) seen.push_back(j);
    }
    ViewTerms& t = terms[k];
    t.J.resize(2 * static_cast<int>(seen.size()), m);
    for (size_t i = 0; i < seen.size(); ++i) {
      t.J.middleRows<2>(2 * static_cast<int>(i)) =
          HandEyeProjectionJacobian(camera_, layout_, result.points_O, result.X_BO, X_BC, seen[i]);
    }
    // d(pixels)/d(flange pose): the X_EC columns (the camera moved in C) through A.
    t.G = t.J.rightCols<6>() * A;
    const Eigen::MatrixXd pose_part = t.G * view_covariances_[k] * t.G.transpose();
    pose_variance_sum += pose_part.trace();
    coordinates += static_cast<int>(pose_part.rows());
  }
  if (coordinates == 0) return std::nullopt;
  const double pixel_variance = std::max(fit_sigma * fit_sigma - pose_variance_sum / coordinates,
                                         0.01 * fit_sigma * fit_sigma);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m, m);
  for (size_t k = 0; k < views_.size(); ++k) {
    const ViewTerms& t = terms[k];
    if (t.J.rows() == 0) continue;
    Eigen::MatrixXd C = t.G * view_covariances_[k] * t.G.transpose();
    C.diagonal().array() += pixel_variance;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(C);
    H.noalias() += t.J.transpose() * ldlt.solve(t.J);
  }
  Matrix6 J_prior;
  HandEyePriorResidual(prior, result.X_EC, &J_prior);
  H.bottomRightCorner<6, 6>() += J_prior.transpose() * prior.Weights().asDiagonal() * J_prior;
  H = 0.5 * (H + H.transpose());
  const InformationAnalysis analysis = AnalyseInformation(H, HandEyeUnknownNames(layout_));
  if (!analysis.full_rank()) return std::nullopt;
  return Matrix6(analysis.covariance.bottomRightCorner<6, 6>());
}

std::optional<TargetHandEyeRefinement> HandEyeRefiner::MaybeRefine(int64_t utime,
                                                             const Eigen::Matrix3Xd& points_O,
                                                             const Pose& X_BO, const Pose& X_EC) {
  if (!options_.enabled || static_cast<int>(views_.size()) < options_.min_views) {
    return std::nullopt;
  }
  if (last_refine_utime_ != 0 &&
      1e-6 * static_cast<double>(utime - last_refine_utime_) < options_.refine_interval_s) {
    return std::nullopt;
  }
  last_refine_utime_ = utime;
  TargetHandEyeRefinement refinement;
  refinement.utime = views_.back().utime;
  refinement.num_views = static_cast<int>(views_.size());
  BundleAdjustmentOptions ba;
  ba.max_iterations = options_.max_iterations;
  ba.estimate_hand_eye = true;
  HandEyePrior prior;
  prior.X_EC = X_EC_config_;
  prior.translation_std = Vector3::Constant(options_.prior_translation_std);
  prior.rotation_std = Vector3::Constant(options_.prior_rotation_std);
  ba.hand_eye_prior = prior;
  std::ostringstream msg;
  msg << "hand-eye refinement over " << views_.size() << " views: ";
  BundleAdjustmentResult result;
  try {
    result = AdjustBundle(camera_, layout_, X_EC, views_, points_O, X_BO, pixel_std_, ba);
  } catch (const std::exception& e) {
    msg << "failed (" << e.what() << "); X_EC not refined";
    refinement.X_EC = X_EC;
    refinement.message = msg.str();
    return refinement;
  }
  // The covariance at the residuals' own noise (see the header). Not a scaling of the
  // covariance found at pixel_std: the prior's information is not the pixels' and does not
  // scale with their noise, so the adjustment is run once more from its own estimate with the
  // pixels weighted by sigma (it starts converged). A fit exact to round-off is floored at
  // 1e-3 pixel_std, so its pixels dominate any prior a million to one.
  const int residuals = 2 * result.num_measurements;
  const double sigma =
      residuals > result.num_unknowns
          ? result.rms_px * std::sqrt(static_cast<double>(residuals) /
                                      static_cast<double>(residuals - result.num_unknowns))
          : pixel_std_;
  if (sigma < pixel_std_ && result.converged) {
    try {
      BundleAdjustmentResult at_sigma =
          AdjustBundle(camera_, layout_, result.X_EC, views_, result.points_O, result.X_BO,
                       std::max(sigma, 1e-3 * pixel_std_), ba);
      if (at_sigma.converged) result = std::move(at_sigma);
    } catch (const std::exception&) {
      // Kept at pixel_std: the first adjustment's covariance is the larger, so no trust is
      // gained by this failing.
    }
  }
  refinement.X_EC = result.X_EC;
  refinement.translation_std = result.X_EC_translation_std;
  refinement.rotation_std = result.X_EC_rotation_std;
  if (result.converged && result.observable()) {
    const std::optional<Matrix6> honest =
        CovarianceWithPoseNoise(result, std::min(sigma, pixel_std_), prior);
    if (honest) {
      refinement.rotation_std = honest->diagonal().head<3>().cwiseMax(0.0).cwiseSqrt();
      refinement.translation_std = honest->diagonal().tail<3>().cwiseMax(0.0).cwiseSqrt();
    }
  }
  refinement.points_O = result.points_O;
  refinement.beta_O = result.beta_O;
  refinement.model_covariance = result.model_covariance;
  refinement.X_BO = result.X_BO;
  refinement.rms_px = result.rms_px;
  const Vector3 dp = X_EC_config_.inverse(Eigen::Isometry).linear() *
                     (result.X_EC.translation() - X_EC_config_.translation());
  const double angle =
      Eigen::AngleAxisd(X_EC_config_.linear().transpose() * result.X_EC.linear()).angle();
  msg << "X_EC " << std::fixed << std::setprecision(2) << kMm * dp.norm() << " mm, "
      << std::setprecision(3) << kDeg * angle << " deg from camera.yaml's, std "
      << Figures(refinement.translation_std, kMm, 3) << " mm, "
      << Figures(refinement.rotation_std, kDeg, 4) << " deg at the fit's " << std::setprecision(3)
      << std::min(sigma, pixel_std_) << " px; ";
  const bool small = result.observable() &&
                     (refinement.translation_std.array() <= options_.trusted_translation_std).all() &&
                     (refinement.rotation_std.array() <= options_.trusted_rotation_std).all();
  const bool fits = result.rms_px <= options_.max_rms_ratio * pixel_std_;
  if (!result.converged) {
    msg << "not trusted: the adjustment did not converge (" << result.termination << ")";
  } else if (!result.observable()) {
    msg << "not trusted: the views leave " << result.num_unknowns - result.information_rank
        << " combination(s) unobserved";
    if (!result.null_directions.empty()) msg << " (" << result.null_directions[0].description << ")";
    msg << "; the excitation must change depth and aim (docs/decoupled_ekf.md)";
  } else if (!small) {
    msg << "not trusted yet: std above " << kMm * options_.trusted_translation_std << " mm / "
        << std::setprecision(3) << kDeg * options_.trusted_rotation_std
        << " deg (hand_eye.trusted_*_std)";
  } else if (!fits) {
    msg << "not trusted: the residuals fit " << std::setprecision(2) << result.rms_px
        << " px, above " << options_.max_rms_ratio << " x the " << pixel_std_
        << " px pixel noise (intrinsics, tracking or a moving target?)";
  } else {
    refinement.trusted = true;
    msg << "trusted";
  }
  refinement.message = msg.str();
  return refinement;
}

}  // namespace pbvs
