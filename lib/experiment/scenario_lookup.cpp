#include "experiment/scenario_lookup.h"

#include <fstream>
#include <stdexcept>
#include <vector>

namespace pbvs {
namespace {

bool IsReadable(const std::string& path) { return std::ifstream(path).good(); }

}  // namespace

std::string FindScenarioFile(const std::string& name_or_path) {
  if (IsReadable(name_or_path)) return name_or_path;
  std::vector<std::string> candidates = {"config/scenarios/" + name_or_path + ".yaml"};
#ifdef PBVS_SOURCE_DIR
  candidates.push_back(std::string(PBVS_SOURCE_DIR) + "/config/scenarios/" + name_or_path +
                       ".yaml");
#endif
  std::string looked;
  for (const std::string& candidate : candidates) {
    if (IsReadable(candidate)) return candidate;
    looked += " " + candidate;
  }
  throw std::runtime_error("scenario '" + name_or_path +
                           "': expected a scenario file or a name in config/scenarios/, found "
                           "neither (looked at " + name_or_path + looked + ")");
}

}  // namespace pbvs
