#include "config/yaml_reader.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "geometry/roll_pitch_yaw.h"

namespace pbvs {
namespace {

// Long scalars are cut so that a pasted blob does not drown the message.
constexpr size_t kMaxShownScalarLength = 60;
// A mapping's keys are listed in messages up to this many.
constexpr size_t kMaxShownKeys = 6;

std::string JoinPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string FormatMessage(const std::string& file, const std::string& key_path,
                          const std::string& expected, const std::string& received) {
  const std::string where = key_path.empty() ? "top level" : "key '" + key_path + "'";
  return file + ": " + where + ": expected " + expected + ", received " + received;
}

// A quoted or !!str-tagged scalar was written as text on purpose, so it is not a number or a
// bool even if it looks like one ("3" vs 3).
bool IsExplicitString(const YAML::Node& node) {
  return node.Tag() == "!" || node.Tag() == "tag:yaml.org,2002:str";
}

std::string Describe(const YAML::Node& node) {
  if (!node.IsDefined()) return "nothing (key missing)";
  if (node.IsNull()) return "an empty value (null)";
  if (node.IsScalar()) {
    std::string text = node.Scalar();
    if (text.size() > kMaxShownScalarLength) text = text.substr(0, kMaxShownScalarLength) + "...";
    return IsExplicitString(node) ? "\"" + text + "\"" : text;
  }
  if (node.IsSequence()) return "a list of " + std::to_string(node.size());
  std::string keys;
  size_t shown = 0;
  for (const auto& entry : node) {
    if (shown == kMaxShownKeys) {
      keys += ", ...";
      break;
    }
    keys += (shown++ == 0 ? "" : ", ") + entry.first.Scalar();
  }
  return "a mapping {" + keys + "}";
}

// yaml-cpp keeps every duplicate key and lookups silently return the first one, which hides
// a pasted-over value; reject them at load time instead.
void RejectDuplicateKeys(const YAML::Node& node, const std::string& file, const std::string& path) {
  if (node.IsMap()) {
    std::unordered_map<std::string, int> first_line;
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      const int line = entry.first.Mark().line + 1;
      const auto [it, inserted] = first_line.emplace(key, line);
      if (!inserted) {
        throw ConfigError(FormatMessage(file, JoinPath(path, key), "each key once",
                                        "it again at line " + std::to_string(line) +
                                            " (first at line " + std::to_string(it->second) + ")"));
      }
      RejectDuplicateKeys(entry.second, file, JoinPath(path, key));
    }
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) {
      RejectDuplicateKeys(node[i], file, path + "[" + std::to_string(i) + "]");
    }
  }
}

std::string DirectoryOf(const std::string& file) {
  const std::string parent = std::filesystem::path(file).parent_path().string();
  return parent.empty() ? "." : parent;
}

// Parses a whole document, which must be a mapping (an empty one counts as an empty mapping,
// so that every key takes its default).
YAML::Node ParseDocument(const std::string& text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name + ": line " + std::to_string(e.mark.line + 1) + ", column " +
                      std::to_string(e.mark.column + 1) + ": expected valid YAML, received " +
                      e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) {
    throw ConfigError(
        FormatMessage(source_name, "", "a mapping of keys to values", Describe(root)));
  }
  RejectDuplicateKeys(root, source_name, "");
  return root;
}

// A deep copy of `base` with `overrides` merged in (mappings recursively, anything else
// replaced).
YAML::Node Merge(const YAML::Node& base, const YAML::Node& overrides) {
  if (!base.IsMap() || !overrides.IsMap()) return YAML::Clone(overrides);
  YAML::Node merged = YAML::Clone(base);
  for (const auto& entry : overrides) {
    const std::string key = entry.first.Scalar();
    const YAML::Node& old_value = base[key];
    merged[key] =
        old_value.IsDefined() ? Merge(old_value, entry.second) : YAML::Clone(entry.second);
  }
  return merged;
}

}  // namespace

// A config's `base` chain ends within this many files.
constexpr int kMaxBaseDepth = 8;

struct YamlReader::Impl {
  std::string file;
  std::string directory;
  std::string key_path;
  YAML::Node node;

  // The node at `key`, undefined if this is not a mapping or the key is absent. Const access
  // so that a lookup never inserts the key.
  YAML::Node Lookup(const std::string& key) const {
    const YAML::Node& self = node;
    if (!self.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    return self[key];
  }

  std::string PathOf(const std::string& key) const {
    return key.empty() ? key_path : JoinPath(key_path, key);
  }

  [[noreturn]] void FailAt(const std::string& path, const std::string& expected,
                           const std::string& received) const {
    throw ConfigError(FormatMessage(file, path, expected, received));
  }

  // The value at `key`; throws if it is absent.
  YAML::Node Require(const std::string& key) const {
    YAML::Node value = Lookup(key);
    if (!value.IsDefined()) FailAt(PathOf(key), "a value", Describe(value));
    return value;
  }

  YamlReader MakeChild(const YAML::Node& child, const std::string& path) const {
    auto impl = std::make_shared<Impl>();
    impl->file = file;
    impl->directory = directory;
    impl->key_path = path;
    impl->node = child;
    return YamlReader(std::move(impl));
  }

  double ToDouble(const YAML::Node& value, const std::string& path) const {
    double result = 0.0;
    if (!value.IsScalar() || IsExplicitString(value) ||
        !YAML::convert<double>::decode(value, result)) {
      FailAt(path, "a finite number", Describe(value));
    }
    if (!std::isfinite(result)) FailAt(path, "a finite number", Describe(value));
    return result;
  }

  int ToInt(const YAML::Node& value, const std::string& path) const {
    int result = 0;
    if (!value.IsScalar() || IsExplicitString(value) ||
        !YAML::convert<int>::decode(value, result)) {
      FailAt(path, "an integer", Describe(value));
    }
    return result;
  }

  bool ToBool(const YAML::Node& value, const std::string& path) const {
    bool result = false;
    if (!value.IsScalar() || IsExplicitString(value) ||
        !YAML::convert<bool>::decode(value, result)) {
      FailAt(path, "true or false", Describe(value));
    }
    return result;
  }

  std::string ToString(const YAML::Node& value, const std::string& path) const {
    if (!value.IsScalar()) FailAt(path, "a string", Describe(value));
    return value.Scalar();
  }
};

YamlReader::YamlReader(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

YamlReader YamlReader::FromFile(const std::string& path) { return FromFile(path, 0); }

YamlReader YamlReader::FromFile(const std::string& path, int depth) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) {
    throw ConfigError("cannot open config file '" + path + "' (no such file)");
  }
  if (std::filesystem::is_directory(path, error)) {
    throw ConfigError("cannot open config file '" + path + "' (it is a directory)");
  }
  std::ifstream stream(path);
  if (!stream) throw ConfigError("cannot open config file '" + path + "' (not readable)");
  std::ostringstream text;
  text << stream.rdbuf();
  auto impl = std::make_shared<Impl>();
  impl->file = path;
  impl->directory = DirectoryOf(path);
  impl->node = ParseDocument(text.str(), path);
  const YAML::Node base = impl->Lookup("extends");
  if (!base.IsDefined()) return YamlReader(std::move(impl));
  // This file is its base with its own keys merged over it.
  if (!base.IsScalar()) {
    throw ConfigError(path + ": key 'extends': expected the path of the config file this one "
                      "changes, received a " + std::string(base.IsMap() ? "mapping" : "sequence"));
  }
  if (depth >= kMaxBaseDepth) {
    throw ConfigError(path + ": key 'extends': expected a chain of at most " +
                      std::to_string(kMaxBaseDepth) + " base files, received a longer one (a "
                      "file that is its own base?)");
  }
  std::string base_path = base.as<std::string>();
  if (!std::filesystem::path(base_path).is_absolute()) {
    base_path = (std::filesystem::path(impl->directory) / base_path).string();
  }
  const YamlReader parent = FromFile(base_path, depth + 1);
  YAML::Node own = YAML::Clone(impl->node);
  own.remove("extends");
  impl->node = Merge(parent.impl_->node, own);
  impl->file = path + " (extending " + base_path + ")";
  return YamlReader(std::move(impl));
}

YamlReader YamlReader::FromString(const std::string& text, const std::string& source_name) {
  auto impl = std::make_shared<Impl>();
  impl->file = source_name;
  impl->directory = ".";
  impl->node = ParseDocument(text, source_name);
  return YamlReader(std::move(impl));
}

YamlReader YamlReader::WithOverrides(const YamlReader& overrides,
                                     const std::string& source_name) const {
  auto impl = std::make_shared<Impl>();
  impl->file = source_name;
  impl->directory = impl_->directory;
  impl->key_path = impl_->key_path;
  impl->node = Merge(impl_->node, overrides.impl_->node);
  return YamlReader(std::move(impl));
}

const std::string& YamlReader::file() const { return impl_->file; }

const std::string& YamlReader::key_path() const { return impl_->key_path; }

std::string YamlReader::directory() const { return impl_->directory; }

bool YamlReader::Has(const std::string& key) const { return impl_->Lookup(key).IsDefined(); }

YamlReader YamlReader::Child(const std::string& key) const {
  const YAML::Node value = impl_->Require(key);
  const std::string path = impl_->PathOf(key);
  if (!value.IsMap()) impl_->FailAt(path, "a mapping", Describe(value));
  return impl_->MakeChild(value, path);
}

std::vector<YamlReader> YamlReader::Sequence(const std::string& key) const {
  const YAML::Node value = impl_->Require(key);
  const std::string path = impl_->PathOf(key);
  if (!value.IsSequence()) impl_->FailAt(path, "a list", Describe(value));
  std::vector<YamlReader> children;
  for (size_t i = 0; i < value.size(); ++i) {
    const std::string element_path = path + "[" + std::to_string(i) + "]";
    // Elements are read by key like any section, so each must be a mapping.
    if (!value[i].IsMap()) impl_->FailAt(element_path, "a mapping", Describe(value[i]));
    children.push_back(impl_->MakeChild(value[i], element_path));
  }
  return children;
}

std::vector<std::string> YamlReader::Keys() const {
  std::vector<std::string> keys;
  if (!impl_->node.IsMap()) return keys;
  for (const auto& entry : impl_->node) keys.push_back(entry.first.Scalar());
  return keys;
}

void YamlReader::RejectUnknownKeys(const std::vector<std::string>& known) const {
  for (const std::string& key : Keys()) {
    bool is_known = false;
    for (const std::string& k : known) is_known = is_known || k == key;
    if (is_known) continue;
    std::string known_list;
    for (size_t i = 0; i < known.size(); ++i) known_list += (i == 0 ? "" : ", ") + known[i];
    impl_->FailAt(impl_->PathOf(key), "one of the known keys {" + known_list + "}",
                  "the unknown key '" + key + "'");
  }
}

double YamlReader::GetDouble(const std::string& key) const {
  return impl_->ToDouble(impl_->Require(key), impl_->PathOf(key));
}

int YamlReader::GetInt(const std::string& key) const {
  return impl_->ToInt(impl_->Require(key), impl_->PathOf(key));
}

bool YamlReader::GetBool(const std::string& key) const {
  return impl_->ToBool(impl_->Require(key), impl_->PathOf(key));
}

std::string YamlReader::GetString(const std::string& key) const {
  return impl_->ToString(impl_->Require(key), impl_->PathOf(key));
}

double YamlReader::GetDouble(const std::string& key, double default_value) const {
  return Has(key) ? GetDouble(key) : default_value;
}

int YamlReader::GetInt(const std::string& key, int default_value) const {
  return Has(key) ? GetInt(key) : default_value;
}

bool YamlReader::GetBool(const std::string& key, bool default_value) const {
  return Has(key) ? GetBool(key) : default_value;
}

std::string YamlReader::GetString(const std::string& key, const std::string& default_value) const {
  return Has(key) ? GetString(key) : default_value;
}

Eigen::VectorXd YamlReader::GetVector(const std::string& key, int expected_size) const {
  const YAML::Node value = impl_->Require(key);
  const std::string path = impl_->PathOf(key);
  const std::string expected = expected_size < 0
                                   ? "a list of numbers"
                                   : "a list of " + std::to_string(expected_size) + " numbers";
  if (!value.IsSequence()) impl_->FailAt(path, expected, Describe(value));
  const int size = static_cast<int>(value.size());
  if (expected_size >= 0 && size != expected_size) {
    impl_->FailAt(path, expected, Describe(value));
  }
  Eigen::VectorXd result(size);
  for (int i = 0; i < size; ++i) {
    result[i] = impl_->ToDouble(value[i], path + "[" + std::to_string(i) + "]");
  }
  return result;
}

std::vector<int> YamlReader::GetIntList(const std::string& key) const {
  const YAML::Node value = impl_->Require(key);
  const std::string path = impl_->PathOf(key);
  if (!value.IsSequence()) impl_->FailAt(path, "a list of integers", Describe(value));
  std::vector<int> result;
  for (size_t i = 0; i < value.size(); ++i) {
    result.push_back(impl_->ToInt(value[i], path + "[" + std::to_string(i) + "]"));
  }
  return result;
}

std::string YamlReader::GetPath(const std::string& key) const {
  const std::string text = GetString(key);
  if (text.empty()) Fail(key, "a file path", "an empty string");
  const std::filesystem::path path(text);
  if (path.is_absolute()) return text;
  return (std::filesystem::path(impl_->directory) / path).lexically_normal().string();
}

Pose YamlReader::GetPose(const std::string& key) const {
  const YamlReader pose = Child(key);
  pose.RejectUnknownKeys({"translation", "rpy", "rpy_deg"});
  const bool has_rpy = pose.Has("rpy");
  const bool has_rpy_deg = pose.Has("rpy_deg");
  if (has_rpy && has_rpy_deg) {
    Fail(key, "either 'rpy' (rad) or 'rpy_deg' (deg)", "both");
  }
  if (!has_rpy && !has_rpy_deg) {
    Fail(key, "a rotation as 'rpy' (rad) or 'rpy_deg' (deg)", "neither");
  }
  const Vector3 p = pose.GetVector("translation", 3);
  const Vector3 rpy = has_rpy ? Vector3(pose.GetVector("rpy", 3))
                              : Vector3(pose.GetVector("rpy_deg", 3) * (M_PI / 180.0));
  return MakePose(RotationFromRpy(rpy), p);
}

void YamlReader::Fail(const std::string& key, const std::string& expected,
                      const std::string& received) const {
  impl_->FailAt(impl_->PathOf(key), expected, received);
}

void YamlReader::Check(const std::string& key, const std::string& expected,
                       const std::function<void()>& check) const {
  try {
    check();
  } catch (const std::invalid_argument& e) {
    Fail(key, expected, e.what());
  }
}

}  // namespace pbvs
