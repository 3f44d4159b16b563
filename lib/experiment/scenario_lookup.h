#pragma once

#include <string>

namespace pbvs {

// A scenario argument is a file path, or a name looked up as config/scenarios/<name>.yaml
// under the working directory and then under the source tree the binary was built from.
// Throws std::runtime_error listing the places it looked.
std::string FindScenarioFile(const std::string& name_or_path);
// The same for a study, in config/studies/.
std::string FindStudyFile(const std::string& name_or_path);

}  // namespace pbvs
