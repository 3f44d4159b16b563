#include "config/target_config.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "target/target_frame.h"

namespace pbvs {
namespace {

constexpr double kFrameTolerance = 1e-9;  // m

}  // namespace

TargetLayout TargetConfig::layout() const {
  return TargetLayout(labels, origin_label, axis_label, plane_label);
}

TargetConfig LoadTargetConfig(const std::string& path) {
  return LoadTargetConfig(YamlReader::FromFile(path));
}

TargetConfig LoadTargetConfig(const YamlReader& reader) {
  reader.RejectUnknownKeys({"features", "frame"});
  TargetConfig config;
  const std::vector<YamlReader> features = reader.Sequence("features");
  if (features.size() < 3) {
    reader.Fail("features", "at least 3 features", std::to_string(features.size()));
  }
  config.points_O.resize(3, static_cast<int>(features.size()));
  for (size_t j = 0; j < features.size(); ++j) {
    features[j].RejectUnknownKeys({"label", "position", "dot_diameter"});
    config.labels.push_back(features[j].GetInt("label"));
    config.points_O.col(static_cast<int>(j)) = features[j].GetVector("position", 3);
    const double diameter = features[j].GetDouble("dot_diameter", 0.006);
    if (diameter <= 0.0) features[j].Fail("dot_diameter", "a size > 0 m", std::to_string(diameter));
    config.dot_diameters.push_back(diameter);
  }
  const YamlReader frame = reader.Child("frame");
  frame.RejectUnknownKeys({"origin", "axis", "plane"});
  config.origin_label = frame.GetInt("origin");
  config.axis_label = frame.GetInt("axis");
  config.plane_label = frame.GetInt("plane");
  TargetLayout layout = [&] {
    try {
      return config.layout();
    } catch (const std::invalid_argument& e) {
      reader.Fail("frame", "three distinct labels of listed features, and distinct labels",
                  e.what());
    }
  }();
  TargetFrame target_frame;
  try {
    target_frame = EstablishTargetFrame(layout, config.points_O);
  } catch (const std::domain_error& e) {
    reader.Fail("features", "frame features that are neither coincident nor collinear",
                e.what());
  }
  const double frame_error = (target_frame.points_O - config.points_O).cwiseAbs().maxCoeff();
  if (frame_error > kFrameTolerance) {
    std::ostringstream received;
    received << "points off that frame by up to " << frame_error << " m";
    reader.Fail("features",
                "positions in the target frame of the frame features (origin at 0, axis "
                "feature on +x, plane feature in the xy-plane with y > 0)",
                received.str());
  }
  return config;
}

}  // namespace pbvs
