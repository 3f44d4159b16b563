#pragma once
// Loads an ellipse excitation motion: {center: [x, y, z] (m), radii: [rx, ry] (m),
// period: s, yaw_deg: deg}; center, radii and period are required.

#include "config/yaml_fields.h"
#include "config/yaml_reader.h"
#include "robot/camera_motion.h"

namespace pbvs {

// Throws ConfigError naming the key (and EllipseMotion::Validate's complaint).
EllipseMotion LoadEllipseMotion(const YamlReader& reader);
// The range checks of LoadEllipseMotion on a motion already read from `reader` (a struct that
// reads its motion through Serialize).
void CheckEllipseMotion(const YamlReader& reader, const EllipseMotion& motion);

template <typename Archive>
void Serialize(Archive* a, EllipseMotion* o) {
  a->Visit("center", &o->center_B, Presence::kRequired);
  a->Visit("radii", &o->radii, Presence::kRequired);
  a->Visit("period", &o->period, Presence::kRequired);
  a->VisitScaled("yaw_deg", &o->yaw, kRadiansPerDegree);
}

}  // namespace pbvs
