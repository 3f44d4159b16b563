#pragma once
// Which features a target has and which three of them define its frame (paper Fig. 2), and
// the model vector beta_O of the 3p-6 free coordinates (eq. 15).

#include <string>
#include <vector>

#include <Eigen/Core>

namespace pbvs {

class TargetLayout {
 public:
  // `labels` in model order (the order of every per-feature array in the library).
  // Throws std::invalid_argument for p < 3, duplicate labels, or frame labels that are
  // missing or not distinct.
  TargetLayout(std::vector<int> labels, int origin_label, int axis_label, int plane_label);

  int num_points() const { return static_cast<int>(labels_.size()); }
  // 3p - 6: the origin has no free coordinate, the axis feature only X, the plane one X, Y.
  int num_free() const { return 3 * num_points() - 6; }
  const std::vector<int>& labels() const { return labels_; }
  int origin_index() const { return origin_index_; }
  int axis_index() const { return axis_index_; }
  int plane_index() const { return plane_index_; }
  int origin_label() const { return labels_[origin_index_]; }
  int axis_label() const { return labels_[axis_index_]; }
  int plane_label() const { return labels_[plane_index_]; }
  // Model index of a label, or -1.
  int IndexOfLabel(int label) const;

  // Rows of the stacked 3p point vector [X_1 Y_1 Z_1 X_2 ...] that beta_O holds, in the
  // paper's order (eq. 15 for p = 5: X1; X2 Y2 Z2; X3 Y3 Z3; X4 Y4).
  const std::vector<int>& free_rows() const { return free_rows_; }
  // "X1", "Y2", ... for each entry of beta_O (tables, CSV headers).
  std::vector<std::string> CoordinateNames() const;

  // beta_O -> the p points in O (3 x p) and back. ModelVectorFromPoints drops the
  // coordinates the frame fixes at zero without checking them.
  Eigen::Matrix3Xd PointsFromModelVector(const Eigen::VectorXd& beta_O) const;
  Eigen::VectorXd ModelVectorFromPoints(const Eigen::Matrix3Xd& points_O) const;

 private:
  std::vector<int> labels_;
  int origin_index_ = -1;
  int axis_index_ = -1;
  int plane_index_ = -1;
  std::vector<int> free_rows_;
};

}  // namespace pbvs
