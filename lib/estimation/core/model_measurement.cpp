#include "estimation/core/model_measurement.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "estimation/core/midpoint.h"
#include "target/target_frame.h"

namespace pbvs {

const char* ToString(ModelSkipKind kind) {
  switch (kind) {
    case ModelSkipKind::kNone:
      return "none";
    case ModelSkipKind::kFeatureMissing:
      return "feature missing";
    case ModelSkipKind::kLowParallax:
      return "low parallax";
    case ModelSkipKind::kDegenerate:
      return "degenerate";
  }
  return "unknown";
}

bool BuildModelMeasurement(const PinholeCamera& camera, const TargetLayout& layout,
                           const Pose& X_EC, const View& previous, const View& current,
                           const ModelPairOptions& options, ModelMeasurement* measurement,
                           ModelSkip* skip) {
  const auto fail = [&](ModelSkipKind kind, const std::string& reason) {
    skip->kind = kind;
    skip->reason = reason;
    return false;
  };
  const int p = layout.num_points();
  for (const View* view : {&previous, &current}) {
    if (view->uv_px.cols() != p || static_cast<int>(view->found.size()) != p) {
      std::ostringstream msg;
      msg << "model measurement: expected " << p << " features per view, received "
          << view->uv_px.cols() << " positions and " << view->found.size() << " flags";
      throw std::invalid_argument(msg.str());
    }
  }
  auto seen_in_both = [&](int j) {
    return previous.found[j] && current.found[j] && previous.uv_px.col(j).allFinite() &&
           current.uv_px.col(j).allFinite();
  };
  const std::vector<int> frame_features = {layout.origin_index(), layout.axis_index(),
                                           layout.plane_index()};
  bool has_frame = true;
  std::string missing;
  for (const int j : frame_features) {
    if (!seen_in_both(j)) {
      has_frame = false;
      missing += (missing.empty() ? "" : ", ") + std::to_string(layout.labels()[j]);
    }
  }
  if (!has_frame && options.require_frame_features) {
    return fail(ModelSkipKind::kFeatureMissing,
                "frame feature " + missing + " missing from a view (eq. 8 needs origin " +
                    std::to_string(layout.origin_label()) + ", axis " +
                    std::to_string(layout.axis_label()) + " and plane " +
                    std::to_string(layout.plane_label()) + " in both)");
  }
  int in_both = 0;
  for (int j = 0; j < p; ++j) in_both += seen_in_both(j) ? 1 : 0;
  if (in_both == 0) return fail(ModelSkipKind::kFeatureMissing, "no feature in both views");
  // Eq. (4) and (6): both cameras in the current end-effector frame E_k.
  const Pose X_EkC_current = X_EC;
  const Pose X_EkC_previous = current.X_BE.inverse() * previous.X_BE * X_EC;
  Eigen::Matrix3Xd points_E = Eigen::Matrix3Xd::Zero(3, p);
  std::vector<Matrix3> covariances(p, Matrix3::Zero());
  std::vector<bool> triangulated(p, false);
  ModelMeasurement result;
  result.min_parallax = M_PI;
  // A pair too close for the threshold is no parallax whether its rays still meet (the
  // angle check below) or are parallel, as for two views from one place (the triangulation's
  // domain error): test the ray angles first.
  for (int j = 0; j < p; ++j) {
    if (!seen_in_both(j)) continue;
    const Vector3 d_previous = X_EkC_previous.linear() * camera.Ray(previous.uv_px.col(j));
    const Vector3 d_current = X_EkC_current.linear() * camera.Ray(current.uv_px.col(j));
    const double angle = std::atan2(d_previous.cross(d_current).norm(), d_previous.dot(d_current));
    if (angle < options.min_parallax || angle < 1e-9) {
      std::ostringstream msg;
      msg << "parallax " << std::fixed << std::setprecision(2) << angle * 180.0 / M_PI
          << " deg of feature " << layout.labels()[j] << " below the threshold "
          << options.min_parallax * 180.0 / M_PI << " deg";
      return fail(ModelSkipKind::kLowParallax, msg.str());
    }
  }
  try {
    for (int j = 0; j < p; ++j) {
      if (!seen_in_both(j)) continue;
      const TriangulatedPoint point =
          TriangulateMidpoint(camera, X_EkC_previous, previous.uv_px.col(j), X_EkC_current,
                              current.uv_px.col(j), options.pixel_std);
      points_E.col(j) = point.p_A;
      covariances[j] = point.covariance;
      triangulated[j] = true;
      result.min_parallax = std::min(result.min_parallax, point.parallax);
      result.max_gap = std::max(result.max_gap, point.gap);
    }
  } catch (const std::domain_error& e) {
    return fail(ModelSkipKind::kDegenerate, e.what());
  }
  if (result.min_parallax < options.min_parallax) {
    std::ostringstream msg;
    msg << "parallax " << std::fixed << std::setprecision(2) << result.min_parallax * 180.0 / M_PI
        << " deg below the threshold " << options.min_parallax * 180.0 / M_PI << " deg";
    return fail(ModelSkipKind::kLowParallax, msg.str());
  }
  if (has_frame) {
    try {
      // Missing non-frame points do not affect the frame (eq. 8 uses origin, axis, plane).
      result.X_EO = EstablishTargetFrame(layout, points_E).X_AO;
      result.has_frame = true;
    } catch (const std::domain_error& e) {
      if (options.require_frame_features) return fail(ModelSkipKind::kDegenerate, e.what());
    }
  }
  for (int j = 0; j < p; ++j) {
    if (triangulated[j] && j != layout.origin_index()) result.point_indices.push_back(j);
  }
  result.X_BE = current.X_BE;
  result.X_BC_previous = previous.X_BE * X_EC;
  result.X_BC_current = current.X_BE * X_EC;
  result.points_E = points_E;
  result.triangulated = triangulated;
  result.point_covariances = covariances;
  const int m = static_cast<int>(result.point_indices.size());
  result.p_E.resize(3 * m);
  result.covariance = Eigen::MatrixXd::Zero(3 * m, 3 * m);
  for (int k = 0; k < m; ++k) {
    const int j = result.point_indices[k];
    result.p_E.segment<3>(3 * k) = points_E.col(j);
    result.covariance.block<3, 3>(3 * k, 3 * k) = covariances[j];
  }
  *measurement = std::move(result);
  return true;
}

Eigen::VectorXd ModelOutput(const TargetLayout& layout, const Pose& X_EO,
                            const Eigen::VectorXd& beta_O,
                            const std::vector<int>& point_indices) {
  const Eigen::Matrix3Xd points_O = layout.PointsFromModelVector(beta_O);
  Eigen::VectorXd output(3 * point_indices.size());
  for (size_t k = 0; k < point_indices.size(); ++k) {
    output.segment<3>(3 * k) = X_EO * points_O.col(point_indices[k]);
  }
  return output;
}

Eigen::MatrixXd ModelOutputJacobian(const TargetLayout& layout, const Pose& X_EO,
                                    const std::vector<int>& point_indices) {
  // F is linear in beta_O: each free coordinate is one column of R_EO on its point's rows.
  const int m = static_cast<int>(point_indices.size());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(3 * m, layout.num_free());
  const std::vector<int>& free_rows = layout.free_rows();
  for (int i = 0; i < layout.num_free(); ++i) {
    const int point = free_rows[i] / 3, axis = free_rows[i] % 3;
    const auto it = std::find(point_indices.begin(), point_indices.end(), point);
    if (it == point_indices.end()) continue;
    H.block<3, 1>(3 * static_cast<int>(it - point_indices.begin()), i) =
        X_EO.linear().col(axis);
  }
  return H;
}

Eigen::MatrixXd ModelResidualCovariance(const TargetLayout& layout,
                                        const ModelMeasurement& measurement,
                                        const Eigen::VectorXd& beta_O) {
  // r = P_j - X_EO(P) p_O,j(beta) for the measured j: dr/dP = [selection] - d(X_EO p_O,j)/dP,
  // and cov(r) = (dr/dP) Sigma_P (dr/dP)^T with Sigma_P block diagonal.
  const Eigen::Matrix3Xd points_O = layout.PointsFromModelVector(beta_O);
  const int m = static_cast<int>(measurement.point_indices.size());
  const int p = layout.num_points();
  Eigen::MatrixXd G(3 * m, 3 * p);
  for (int k = 0; k < m; ++k) {
    const int j = measurement.point_indices[k];
    G.middleRows<3>(3 * k) =
        -TargetFramePointJacobian(layout, measurement.points_E, points_O.col(j));
    G.block<3, 3>(3 * k, 3 * j) += Matrix3::Identity();
  }
  Eigen::MatrixXd G_Sigma(3 * m, 3 * p);
  for (int j = 0; j < p; ++j) {
    G_Sigma.middleCols<3>(3 * j) = G.middleCols<3>(3 * j) * measurement.point_covariances[j];
  }
  return G_Sigma * G.transpose();
}

}  // namespace pbvs
