#pragma once
// Loads config/target.yaml: the target's features (label, position in the target frame O,
// dot diameter for the renderer) and the three that define O (paper Fig. 2).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "config/yaml_reader.h"
#include "target/target_layout.h"

namespace pbvs {

struct TargetConfig {
  std::vector<int> labels;
  Eigen::Matrix3Xd points_O;         // m, 3 x p, in the target frame
  std::vector<double> dot_diameters; // m
  int origin_label = 0, axis_label = 0, plane_label = 0;
  TargetLayout layout() const;
};

// Checks that the points are given in the frame their frame features define (the origin
// at zero, the axis feature on +x, the plane feature in the xy-plane with y > 0).
TargetConfig LoadTargetConfig(const std::string& path);
TargetConfig LoadTargetConfig(const YamlReader& reader);

}  // namespace pbvs
