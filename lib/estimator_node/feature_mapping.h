#pragma once
// IMAGE_FEATURES carry labelled features in any order; the estimator works in the target
// layout's model order (config/target.yaml, TargetLayout::labels()). This maps one to the
// other: labels the layout does not know are ignored and counted, not fatal.

#include <vector>

#include <Eigen/Core>

#include "lcm_bridge/bus_types.h"
#include "target/target_layout.h"

namespace pbvs {

struct MappedFeatures {
  Eigen::Matrix2Xd uv_px;   // 2 x p, layout order; zero where not found
  std::vector<bool> found;  // p flags: found and finite
  int num_found = 0;
  int num_unknown = 0;    // features whose label is not in the layout
  int num_duplicate = 0;  // repeated labels after the first (FromLcm refuses them anyway)
};

class FeatureLabelMap {
 public:
  explicit FeatureLabelMap(const TargetLayout& layout);

  // The measurement in layout order. A feature marked not found, or with a non-finite
  // position, counts as not found.
  MappedFeatures Map(const std::vector<ImageFeature>& features) const;

  int num_points() const { return static_cast<int>(labels_.size()); }
  const std::vector<int>& labels() const { return labels_; }

 private:
  TargetLayout layout_;
  std::vector<int> labels_;
};

}  // namespace pbvs
