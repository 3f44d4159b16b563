#include "config/motion_config.h"

#include <cmath>
#include <stdexcept>

namespace pbvs {

EllipseMotion LoadEllipseMotion(const YamlReader& reader) {
  reader.RejectUnknownKeys({"center", "radii", "period", "yaw_deg"});
  EllipseMotion motion;
  motion.center_B = reader.GetVector("center", 3);
  motion.radii = reader.GetVector("radii", 2);
  motion.period = reader.GetDouble("period");
  motion.yaw = M_PI / 180.0 * reader.GetDouble("yaw_deg", 0.0);
  if (!(motion.period > 0.0)) {
    reader.Fail("period", "a period > 0 s", std::to_string(motion.period));
  }
  if (motion.radii.minCoeff() < 0.0) reader.Fail("radii", "radii >= 0 m", "a negative radius");
  return motion;
}

}  // namespace pbvs
