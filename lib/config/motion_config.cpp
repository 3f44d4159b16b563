#include "config/motion_config.h"

#include <string>

namespace pbvs {

EllipseMotion LoadEllipseMotion(const YamlReader& reader) {
  EllipseMotion motion;
  ReadYamlFields(reader, &motion);
  CheckEllipseMotion(reader, motion);
  return motion;
}

void CheckEllipseMotion(const YamlReader& reader, const EllipseMotion& motion) {
  // Each range at its own key, so the error names it.
  if (!(motion.period > 0.0)) reader.Fail("period", "a period > 0 s", FormatYamlNumber(motion.period));
  if (motion.radii.minCoeff() < 0.0) reader.Fail("radii", "radii >= 0 m", "a negative radius");
  reader.Check("", "a valid ellipse", [&] { motion.Validate(); });
}

}  // namespace pbvs
