#include "target/target_layout.h"

#include <algorithm>
#include <set>
#include <sstream>
#include <stdexcept>

namespace pbvs {

TargetLayout::TargetLayout(std::vector<int> labels, int origin_label, int axis_label,
                           int plane_label)
    : labels_(std::move(labels)) {
  if (labels_.size() < 3) {
    std::ostringstream msg;
    msg << "target layout: expected at least 3 features, received " << labels_.size();
    throw std::invalid_argument(msg.str());
  }
  if (std::set<int>(labels_.begin(), labels_.end()).size() != labels_.size()) {
    throw std::invalid_argument("target layout: expected distinct feature labels, received "
                                "a duplicate");
  }
  auto find = [this](int label, const char* role) {
    const int index = IndexOfLabel(label);
    if (index < 0) {
      std::ostringstream msg;
      msg << "target layout: " << role << " feature: expected one of the feature labels, "
          << "received " << label;
      throw std::invalid_argument(msg.str());
    }
    return index;
  };
  origin_index_ = find(origin_label, "origin");
  axis_index_ = find(axis_label, "axis");
  plane_index_ = find(plane_label, "plane");
  if (origin_index_ == axis_index_ || origin_index_ == plane_index_ ||
      axis_index_ == plane_index_) {
    std::ostringstream msg;
    msg << "target layout: expected three distinct frame features (origin, axis, plane), "
        << "received " << origin_label << ", " << axis_label << ", " << plane_label;
    throw std::invalid_argument(msg.str());
  }
  for (int j = 0; j < num_points(); ++j) {
    const int free_count = j == origin_index_ ? 0 : j == axis_index_ ? 1 : j == plane_index_ ? 2 : 3;
    for (int c = 0; c < free_count; ++c) free_rows_.push_back(3 * j + c);
  }
}

int TargetLayout::IndexOfLabel(int label) const {
  const auto it = std::find(labels_.begin(), labels_.end(), label);
  return it == labels_.end() ? -1 : static_cast<int>(it - labels_.begin());
}

std::vector<std::string> TargetLayout::CoordinateNames() const {
  static const char kAxes[3] = {'X', 'Y', 'Z'};
  std::vector<std::string> names;
  for (const int row : free_rows_) {
    names.push_back(std::string(1, kAxes[row % 3]) + std::to_string(labels_[row / 3]));
  }
  return names;
}

Eigen::Matrix3Xd TargetLayout::PointsFromModelVector(const Eigen::VectorXd& beta_O) const {
  if (beta_O.size() != num_free()) {
    std::ostringstream msg;
    msg << "target model vector: expected " << num_free() << " coordinates, received "
        << beta_O.size();
    throw std::invalid_argument(msg.str());
  }
  Eigen::Matrix3Xd points_O = Eigen::Matrix3Xd::Zero(3, num_points());
  for (int i = 0; i < num_free(); ++i) points_O.data()[free_rows_[i]] = beta_O[i];
  return points_O;
}

Eigen::VectorXd TargetLayout::ModelVectorFromPoints(const Eigen::Matrix3Xd& points_O) const {
  if (points_O.cols() != num_points()) {
    std::ostringstream msg;
    msg << "target points: expected " << num_points() << " points, received "
        << points_O.cols();
    throw std::invalid_argument(msg.str());
  }
  Eigen::VectorXd beta_O(num_free());
  for (int i = 0; i < num_free(); ++i) beta_O[i] = points_O.data()[free_rows_[i]];
  return beta_O;
}

}  // namespace pbvs
