#pragma once
// IMAGE_FEATURES and FEATURE_PREDICTION (image_features_t) <-> FeatureFrame. Throws
// std::invalid_argument("...: expected X, received Y") on malformed input.

#include "lcm_bridge/bus_types.h"
#include "pbvs/image_feature_t.hpp"
#include "pbvs/image_features_t.hpp"

namespace pbvs {

// Checks: num_features == features.size(); labels unique; u, v finite; window half sizes
// and std finite and >= 0; utime, publish_utime, image_seq >= 0.
FeatureFrame FromLcm(const image_features_t& message);
image_features_t ToLcm(const FeatureFrame& frame);

// One feature, with the same per-feature checks.
ImageFeature FromLcm(const image_feature_t& message);
image_feature_t ToLcm(const ImageFeature& feature);

}  // namespace pbvs
