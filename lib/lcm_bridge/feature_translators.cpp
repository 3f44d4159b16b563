#include "lcm_bridge/feature_translators.h"

#include <cmath>
#include <string>
#include <vector>

#include "lcm_bridge/field_checks.h"

namespace pbvs {
namespace {

// The field checks and pose conversions every translator shares (field_checks.h).
using namespace lcm_bridge_internal;  // NOLINT(build/namespaces)

void CheckFiniteNonNegative(const std::string& where, double value) {
  CheckFinite(where, value);
  if (value < 0.0) ThrowExpected(where, "a value >= 0", std::to_string(value));
}

void CheckFeature(const std::string& where, const image_feature_t& message) {
  // A feature not found has no position: its u, v are ignored (a tracker may send NaN), and
  // the rest of the frame is used.
  if (message.found) {
    CheckFinite(where + ".u", message.u);
    CheckFinite(where + ".v", message.v);
  }
  CheckFiniteNonNegative(where + ".window_half_width", message.window_half_width);
  CheckFiniteNonNegative(where + ".window_half_height", message.window_half_height);
  CheckFiniteNonNegative(where + ".std_u", message.std_u);
  CheckFiniteNonNegative(where + ".std_v", message.std_v);
}

void CheckFrame(const image_features_t& message) {
  CheckNonNegative("image_features_t.utime", message.utime);
  CheckNonNegative("image_features_t.publish_utime", message.publish_utime);
  CheckNonNegative("image_features_t.image_seq", message.image_seq);
  CheckNonNegative("image_features_t.num_features", message.num_features);
  CheckArraySize("image_features_t.features", message.features.size(), message.num_features,
                 "num_features");
  std::vector<int32_t> labels;
  labels.reserve(message.features.size());
  for (int i = 0; i < message.num_features; ++i) {
    CheckFeature(Indexed("image_features_t.features", i), message.features[i]);
    labels.push_back(message.features[i].label);
  }
  CheckUniqueLabels("image_features_t.features", labels, ".label");
}

ImageFeature Translate(const image_feature_t& message) {
  ImageFeature feature;
  feature.label = message.label;
  feature.found = message.found;
  // Not found: a finite last position is kept (the viewer may show it), anything else is 0.
  feature.uv = std::isfinite(message.u) && std::isfinite(message.v)
                   ? Vector2(message.u, message.v)
                   : Vector2(0.0, 0.0);
  feature.window_half_size = Vector2(message.window_half_width, message.window_half_height);
  feature.std_px = Vector2(message.std_u, message.std_v);
  return feature;
}

image_feature_t Translate(const ImageFeature& feature) {
  image_feature_t message;
  message.label = feature.label;
  message.u = feature.uv.x();
  message.v = feature.uv.y();
  message.found = feature.found;
  message.window_half_width = feature.window_half_size.x();
  message.window_half_height = feature.window_half_size.y();
  message.std_u = feature.std_px.x();
  message.std_v = feature.std_px.y();
  return message;
}

}  // namespace

ImageFeature FromLcm(const image_feature_t& message) {
  CheckFeature("image_feature_t", message);
  return Translate(message);
}

image_feature_t ToLcm(const ImageFeature& feature) {
  image_feature_t message = Translate(feature);
  CheckFeature("image_feature_t", message);
  return message;
}

FeatureFrame FromLcm(const image_features_t& message) {
  CheckFrame(message);
  FeatureFrame frame;
  frame.utime = message.utime;
  frame.publish_utime = message.publish_utime;
  frame.image_seq = message.image_seq;
  frame.features.reserve(message.features.size());
  for (const image_feature_t& feature : message.features) {
    frame.features.push_back(Translate(feature));
  }
  return frame;
}

image_features_t ToLcm(const FeatureFrame& frame) {
  image_features_t message{};  // value-initialised: auth (set by the signer) starts zero
  message.utime = frame.utime;
  message.publish_utime = frame.publish_utime;
  message.image_seq = frame.image_seq;
  message.num_features = static_cast<int32_t>(frame.features.size());
  message.features.reserve(frame.features.size());
  for (const ImageFeature& feature : frame.features) {
    message.features.push_back(Translate(feature));
  }
  CheckFrame(message);
  return message;
}

}  // namespace pbvs
