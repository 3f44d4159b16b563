#pragma once
// Typed, validated access to a YAML config file. Every error names the file, the key path,
// what was expected and what was received, e.g.
//   config/camera.yaml: key 'intrinsics.px': expected a finite number > 0, received -3
// Only this file and yaml_reader.cpp include yaml-cpp.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/pose.h"

namespace pbvs {

// Thrown for every config problem; what() is the full message above.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class YamlReader {
 public:
  // Loads a file. Throws ConfigError if it is missing or not valid YAML. A file whose
  // top-level mapping has the key `extends: OTHER.yaml` is OTHER.yaml (relative to this file)
  // with this file's other keys merged over it (as WithOverrides), so a variant of a config
  // names only what it changes; relative paths in the merged document resolve against this
  // file's directory, so a variant stays beside its base.
  static YamlReader FromFile(const std::string& path);
  // Parses text; `source_name` stands in for the file name in messages.
  static YamlReader FromString(const std::string& text, const std::string& source_name);

  // This mapping with `overrides` (a mapping) merged in: a key present in both takes the
  // override's value, recursively for mappings (a sequence is replaced whole). Paths keep
  // resolving relative to this file; messages name `source_name`, e.g. "base.yaml (variant
  // noise_1px of study.yaml)". (Every reader is a mapping: documents and sections must be.)
  YamlReader WithOverrides(const YamlReader& overrides, const std::string& source_name) const;

  const std::string& file() const;
  const std::string& key_path() const;  // "" at the top, else "a.b[2].c"
  // Directory of the file (for resolving relative paths in it), "." for strings.
  std::string directory() const;

  bool Has(const std::string& key) const;
  // A mapping child; throws if missing (unless optional) or not a mapping.
  YamlReader Child(const std::string& key) const;
  // Children of a sequence-valued key.
  std::vector<YamlReader> Sequence(const std::string& key) const;
  // Keys of this mapping, in file order.
  std::vector<std::string> Keys() const;
  // Throws if the mapping holds a key not in `known` (catches typos).
  void RejectUnknownKeys(const std::vector<std::string>& known) const;

  // Required scalars: throw if missing, wrong type, or (double) not finite.
  double GetDouble(const std::string& key) const;
  int GetInt(const std::string& key) const;
  bool GetBool(const std::string& key) const;
  std::string GetString(const std::string& key) const;
  // With defaults: the default is used when the key is absent; a present key must be valid.
  double GetDouble(const std::string& key, double default_value) const;
  int GetInt(const std::string& key, int default_value) const;
  bool GetBool(const std::string& key, bool default_value) const;
  std::string GetString(const std::string& key, const std::string& default_value) const;

  // Fixed-size list of finite numbers, e.g. [0.1, 0.2, 0.3]; size -1 means any size.
  Eigen::VectorXd GetVector(const std::string& key, int expected_size = -1) const;
  std::vector<int> GetIntList(const std::string& key) const;
  // Path relative to this file's directory (absolute paths are kept).
  std::string GetPath(const std::string& key) const;
  // A pose written as {translation: [x, y, z] (m), rpy: [phi, theta, psi] (rad)} with
  // R = Rz(phi) Ry(theta) Rx(psi), or with `rpy_deg` in degrees instead of `rpy`.
  Pose GetPose(const std::string& key) const;

  // Runs a library check (typically an options struct's Validate()) and reports the
  // std::invalid_argument it throws as Fail(key, expected, its message), so that the
  // library's own validation still names this file and key.
  void Check(const std::string& key, const std::string& expected,
             const std::function<void()>& check) const;

  // Builds the error message for a value that parsed but is out of range.
  [[noreturn]] void Fail(const std::string& key, const std::string& expected,
                         const std::string& received) const;

 private:
  struct Impl;
  explicit YamlReader(std::shared_ptr<const Impl> impl);
  static YamlReader FromFile(const std::string& path, int depth);
  std::shared_ptr<const Impl> impl_;
};

}  // namespace pbvs
