#pragma once
// Numbers for the YAML echo of loaded options (every process echoes its config at start):
// the shortest text that reads back to the same double, so the echo shows 0.045 rather than
// 0.044999999999999998 and still reloads to exactly the same options.

#include <string>

namespace pbvs {

std::string FormatYamlNumber(double value);

}  // namespace pbvs
