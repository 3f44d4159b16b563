#include "estimator_node/feature_mapping.h"

namespace pbvs {

FeatureLabelMap::FeatureLabelMap(const TargetLayout& layout)
    : layout_(layout), labels_(layout.labels()) {}

MappedFeatures FeatureLabelMap::Map(const std::vector<ImageFeature>& features) const {
  const int p = num_points();
  MappedFeatures mapped;
  mapped.uv_px = Eigen::Matrix2Xd::Zero(2, p);
  mapped.found.assign(p, false);
  std::vector<bool> seen(p, false);
  for (const ImageFeature& feature : features) {
    const int j = layout_.IndexOfLabel(feature.label);
    if (j < 0) {
      ++mapped.num_unknown;
      continue;
    }
    if (seen[j]) {
      ++mapped.num_duplicate;
      continue;
    }
    seen[j] = true;
    if (!feature.found || !feature.uv.allFinite()) continue;
    mapped.uv_px.col(j) = feature.uv;
    mapped.found[j] = true;
    ++mapped.num_found;
  }
  return mapped;
}

}  // namespace pbvs
