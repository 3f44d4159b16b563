#pragma once
// Loads an ellipse excitation motion: {center: [x, y, z] (m), radii: [rx, ry] (m),
// period: s, yaw_deg: deg}.

#include "config/yaml_reader.h"
#include "robot/camera_motion.h"

namespace pbvs {

EllipseMotion LoadEllipseMotion(const YamlReader& reader);

}  // namespace pbvs
