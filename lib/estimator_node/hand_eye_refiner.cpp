#include "estimator_node/hand_eye_refiner.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "analysis/bundle_adjustment.h"
#include "geometry/so3.h"

namespace pbvs {
namespace {

constexpr double kMm = 1e3;
constexpr double kDeg = 180.0 / M_PI;

void Require(bool ok, const char* field, const char* expected, double received) {
  if (ok) return;
  std::ostringstream msg;
  msg << "hand_eye." << field << ": expected " << expected << ", received " << received;
  throw std::invalid_argument(msg.str());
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
  interval_s_ = options_.view_interval_s;
  last_kept_utime_ = 0;
  last_refine_utime_ = 0;
}

void HandEyeRefiner::AddView(const View& view) {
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
  last_kept_utime_ = view.utime;
  if (static_cast<int>(views_.size()) > options_.max_views) {
    // Keep every second view (the first and the newest among them): the whole span stays,
    // evenly, at twice the spacing.
    std::vector<View> thinned;
    thinned.reserve(views_.size() / 2 + 1);
    for (size_t i = views_.size() % 2 == 0 ? 1 : 0; i < views_.size(); i += 2) {
      thinned.push_back(views_[i]);
    }
    views_ = std::move(thinned);
    interval_s_ *= 2.0;
  }
}

std::optional<HandEyeRefinement> HandEyeRefiner::MaybeRefine(int64_t utime,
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
  HandEyeRefinement refinement;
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
