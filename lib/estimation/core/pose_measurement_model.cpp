#include "estimation/core/pose_measurement_model.h"

#include "geometry/roll_pitch_yaw.h"

namespace pbvs {

PoseMeasurementModel::PoseMeasurementModel(const PinholeCamera& camera, const Pose& X_EC)
    : camera_(camera), X_EC_(X_EC), X_CE_(X_EC.inverse()) {}

Eigen::Matrix2Xd PoseMeasurementModel::Predict(const PoseState& x,
                                               const Eigen::Matrix3Xd& points_O) const {
  const Pose X_CO = X_CE_ * PoseFromVector(PoseVectorOf(x));
  Eigen::Matrix2Xd uv(2, points_O.cols());
  for (int j = 0; j < points_O.cols(); ++j) uv.col(j) = camera_.Project(X_CO * points_O.col(j));
  return uv;
}

void PoseMeasurementModel::PredictWithJacobian(const PoseState& x,
                                               const Eigen::Matrix3Xd& points_O,
                                               const std::vector<int>& indices,
                                               Eigen::VectorXd* predicted,
                                               Eigen::MatrixXd* H) const {
  const PoseVector W = PoseVectorOf(x);
  const Vector3 rpy = W.segment<3>(kPosePhi);
  const Matrix3 R_EO = RotationFromRpy(rpy);
  const std::array<Matrix3, 3> dR = RotationRpyDerivatives(rpy);
  const Matrix3& R_CE = X_CE_.linear();
  const int m = static_cast<int>(indices.size());
  predicted->resize(2 * m);
  H->setZero(2 * m, kPoseStateSize);
  for (int k = 0; k < m; ++k) {
    const Vector3 p_O = points_O.col(indices[k]);
    // p_C = R_CE (R_EO(rpy) p_O + p_EO) + p_CE.
    const Vector3 p_C = X_CE_ * (R_EO * p_O + W.head<3>());
    predicted->segment<2>(2 * k) = camera_.Project(p_C);
    const Eigen::Matrix<double, 2, 3> J_uv_pC = camera_.ProjectJacobian(p_C);
    const Eigen::Matrix<double, 2, 3> J_uv_pE = J_uv_pC * R_CE;
    for (int axis = 0; axis < 3; ++axis) {
      H->block<2, 1>(2 * k, PositionIndexOf(axis)) = J_uv_pE.col(axis);
      H->block<2, 1>(2 * k, PositionIndexOf(3 + axis)) = J_uv_pE * (dR[axis] * p_O);
    }
  }
}

}  // namespace pbvs
