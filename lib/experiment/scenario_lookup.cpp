#include "experiment/scenario_lookup.h"

#include <fstream>
#include <stdexcept>
#include <vector>

namespace pbvs {
namespace {

bool IsReadable(const std::string& path) { return std::ifstream(path).good(); }

// A `what` ("scenario", "study") is looked up in config/<folder>/.
std::string FindConfigFile(const std::string& what, const std::string& folder_name,
                           const std::string& name_or_path) {
  if (IsReadable(name_or_path)) return name_or_path;
  const std::string folder = "config/" + folder_name + "/";
  std::vector<std::string> candidates = {folder + name_or_path + ".yaml"};
#ifdef PBVS_SOURCE_DIR
  candidates.push_back(std::string(PBVS_SOURCE_DIR) + "/" + folder + name_or_path + ".yaml");
#endif
  std::string looked;
  for (const std::string& candidate : candidates) {
    if (IsReadable(candidate)) return candidate;
    looked += " " + candidate;
  }
  throw std::runtime_error(what + " '" + name_or_path + "': expected a " + what +
                           " file or a name in " + folder + ", found neither (looked at " +
                           name_or_path + looked + ")");
}

}  // namespace

std::string FindScenarioFile(const std::string& name_or_path) {
  return FindConfigFile("scenario", "scenarios", name_or_path);
}

std::string FindStudyFile(const std::string& name_or_path) {
  return FindConfigFile("study", "studies", name_or_path);
}

}  // namespace pbvs
