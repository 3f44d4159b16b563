#include "config/target_config.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "config/yaml_fields.h"

#include "target/target_frame.h"

namespace pbvs {
namespace {

constexpr double kFrameTolerance = 1e-9;  // m

// The file's form: a list of features and the three frame features by label.
struct FeatureEntry {
  int label = 0;
  Vector3 position = Vector3::Zero();  // m, in the target frame O
  double dot_diameter = 0.006;         // m
};

struct TargetFile {
  std::vector<FeatureEntry> features;
  int origin = 0, axis = 0, plane = 0;  // labels
};

}  // namespace

// The target file's keys, once (config/yaml_fields.h).
template <typename Archive>
void Serialize(Archive* a, FeatureEntry* f) {
  a->Visit("label", &f->label, Presence::kRequired);
  a->Visit("position", &f->position, Presence::kRequired);
  a->VisitChecked("dot_diameter", &f->dot_diameter, "a size > 0 m",
                  [](double value) { return value > 0.0; });
}

template <typename Archive>
void Serialize(Archive* a, TargetFile* t) {
  a->VisitSequence("features", &t->features, Presence::kRequired);
  a->VisitSection("frame", [t](auto* s) {
    s->Visit("origin", &t->origin, Presence::kRequired);
    s->Visit("axis", &t->axis, Presence::kRequired);
    s->Visit("plane", &t->plane, Presence::kRequired);
  }, Presence::kRequired);
}

TargetLayout TargetConfig::layout() const {
  return TargetLayout(labels, origin_label, axis_label, plane_label);
}

TargetConfig LoadTargetConfig(const std::string& path) {
  return LoadTargetConfig(YamlReader::FromFile(path));
}

TargetConfig LoadTargetConfig(const YamlReader& reader) {
  TargetFile file;
  ReadYamlFields(reader, &file);
  const std::vector<YamlReader> features = reader.Sequence("features");
  if (features.size() < 3) {
    reader.Fail("features", "at least 3 features", std::to_string(features.size()));
  }
  TargetConfig config;
  config.points_O.resize(3, static_cast<int>(features.size()));
  for (size_t j = 0; j < features.size(); ++j) {
    const int label = file.features[j].label;
    for (size_t i = 0; i < j; ++i) {
      if (config.labels[i] == label) {
        features[j].Fail("label", "a label no other feature has",
                         std::to_string(label) + ", the label of features[" +
                             std::to_string(i) + "]");
      }
    }
    config.labels.push_back(label);
    config.points_O.col(static_cast<int>(j)) = file.features[j].position;
    config.dot_diameters.push_back(file.features[j].dot_diameter);
  }
  const YamlReader frame = reader.Child("frame");
  config.origin_label = file.origin;
  config.axis_label = file.axis;
  config.plane_label = file.plane;
  std::string label_list;
  for (const int label : config.labels) {
    label_list += (label_list.empty() ? "" : ", ") + std::to_string(label);
  }
  for (const auto& [role, label] : {std::make_pair("origin", config.origin_label),
                                    std::make_pair("axis", config.axis_label),
                                    std::make_pair("plane", config.plane_label)}) {
    if (std::find(config.labels.begin(), config.labels.end(), label) == config.labels.end()) {
      frame.Fail(role, "one of the feature labels {" + label_list + "}", std::to_string(label));
    }
  }
  if (config.origin_label == config.axis_label || config.origin_label == config.plane_label ||
      config.axis_label == config.plane_label) {
    frame.Fail("", "three distinct feature labels (origin, axis, plane)",
               std::to_string(config.origin_label) + ", " + std::to_string(config.axis_label) +
                   ", " + std::to_string(config.plane_label));
  }
  TargetLayout layout = [&] {
    try {
      return config.layout();
    } catch (const std::invalid_argument& e) {
      reader.Fail("frame", "a valid target layout", e.what());
    }
  }();
  TargetFrame target_frame;
  try {
    target_frame = EstablishTargetFrame(layout, config.points_O);
  } catch (const std::domain_error& e) {
    reader.Fail("features", "frame features that are neither coincident nor collinear",
                e.what());
  }
  // Blame the first frame feature (origin, axis, plane) that is off, as a misplaced one moves
  // every point; else the feature furthest from where the frame puts it.
  const Eigen::RowVectorXd offsets = (target_frame.points_O - config.points_O).colwise().norm();
  Eigen::Index worst = 0;
  double frame_error = offsets.maxCoeff(&worst);
  for (const int j : {layout.origin_index(), layout.axis_index(), layout.plane_index()}) {
    if (offsets[j] > kFrameTolerance) {
      worst = j;
      frame_error = offsets[j];
      break;
    }
  }
  if (frame_error > kFrameTolerance) {
    std::ostringstream received;
    const Eigen::IOFormat list(Eigen::StreamPrecision, Eigen::DontAlignCols, ", ", ", ");
    received << "[" << config.points_O.col(worst).transpose().format(list) << "], " << frame_error
             << " m off that frame";
    features[worst].Fail("position",
                         "a position in the target frame of the frame features (origin at 0, "
                         "axis feature on +x, plane feature in the xy-plane with y > 0)",
                         received.str());
  }
  return config;
}

}  // namespace pbvs
