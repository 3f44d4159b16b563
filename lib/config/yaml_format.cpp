#include "config/yaml_format.h"

#include <iomanip>
#include <limits>
#include <sstream>

namespace pbvs {

std::string FormatYamlNumber(double value) {
  if (value == 0.0) return "0";  // also turns -0 into 0
  std::string text;
  for (int digits = 15; digits <= std::numeric_limits<double>::max_digits10; ++digits) {
    std::ostringstream out;
    out << std::setprecision(digits) << value;
    text = out.str();
    if (std::stod(text) == value) break;
  }
  return text;
}

}  // namespace pbvs
