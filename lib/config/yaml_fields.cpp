#include "config/yaml_fields.h"

#include "geometry/roll_pitch_yaw.h"

namespace pbvs {

std::string YamlWriteArchive::List(const Eigen::VectorXd& values) {
  std::string text = "[";
  for (int i = 0; i < values.size(); ++i) text += (i ? ", " : "") + FormatYamlNumber(values[i]);
  return text + "]";
}

void YamlWriteArchive::VisitPose(const char* key, const Pose* value, Presence) {
  const Eigen::Vector3d rpy_deg = RpyFromRotation(value->linear()) / kRadiansPerDegree;
  Add(key, "{translation: " + List(value->translation()) + ", rpy_deg: " + List(rpy_deg) + "}");
}

}  // namespace pbvs
