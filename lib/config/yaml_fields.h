#pragma once
// An options struct's YAML keys declared once, in the spirit of Drake's Serialize and
// DRAKE_NVP. Its loader header declares one function listing every field:
//
//   template <typename Archive>
//   void Serialize(Archive* a, NisMonitorOptions* o) {
//     a->Visit("window", &o->window);
//     a->Visit("false_alarm", &o->false_alarm);
//   }
//
// and the same list then reads the struct (every key optional, the struct's default kept
// where it is absent; any other key refused, naming the known ones), and writes it back
// (the start-up echo, which reloads to the same struct). Nested option structs are
// VisitChild, enumerations VisitEnum with their names. The archives only ever see the
// fields through these calls, so a key cannot be read without being checked and written.

#include <string>
#include <utility>
#include <vector>

#include "config/yaml_format.h"
#include "config/yaml_reader.h"

namespace pbvs {

template <typename Enum>
using EnumNames = std::vector<std::pair<Enum, const char*>>;

// Most keys are optional (the struct's default stays); a required one is an error if absent.
enum class Presence { kOptional, kRequired };

// A value stored in one unit and written in another: angles in rad in the struct, in deg
// at the key (struct units per key unit, as the loaders have always multiplied).
inline constexpr double kRadiansPerDegree = 3.14159265358979323846 / 180.0;

// The keys a Serialize declares (for the unknown-key check).
class YamlKeyArchive {
 public:
  template <typename T>
  void Visit(const char* key, T*) {
    keys.push_back(key);
  }
  template <typename Enum>
  void VisitEnum(const char* key, Enum*, const EnumNames<Enum>&) {
    keys.push_back(key);
  }
  template <typename T>
  void VisitChild(const char* key, T*, const char* /*expected*/) {
    keys.push_back(key);
  }
  void VisitIntOrAuto(const char* key, int*, int, int, const char*) { keys.push_back(key); }
  template <typename T>
  void Visit(const char* key, T*, Presence) {
    keys.push_back(key);
  }
  template <typename T>
  void VisitScaled(const char* key, T*, double) {
    keys.push_back(key);
  }
  void VisitPose(const char* key, Pose*) { keys.push_back(key); }
  template <typename F>
  void VisitSection(const char* key, F&&, Presence = Presence::kOptional,
                    const std::vector<std::string>& = {}) {
    keys.push_back(key);
  }
  std::vector<std::string> keys;
};

template <typename Options>
void ReadYamlFields(const YamlReader& reader, Options* options,
                    std::vector<std::string> other_keys = {});

class YamlReadArchive {
 public:
  explicit YamlReadArchive(const YamlReader& reader) : reader_(reader) {}
  void Visit(const char* key, double* value) { *value = reader_.GetDouble(key, *value); }
  void Visit(const char* key, int* value) { *value = reader_.GetInt(key, *value); }
  void Visit(const char* key, bool* value) { *value = reader_.GetBool(key, *value); }
  void Visit(const char* key, std::string* value) { *value = reader_.GetString(key, *value); }
  template <typename Enum>
  void VisitEnum(const char* key, Enum* value, const EnumNames<Enum>& names) {
    if (!reader_.Has(key)) return;
    const std::string text = reader_.GetString(key);
    std::string expected;
    for (size_t i = 0; i < names.size(); ++i) {
      if (text == names[i].second) {
        *value = names[i].first;
        return;
      }
      expected += (i == 0 ? "'" : i + 1 == names.size() ? " or '" : ", '") +
                  std::string(names[i].second) + "'";
    }
    reader_.Fail(key, expected, "'" + text + "'");
  }
  // A required key: absent, it is an error naming the key.
  template <typename T>
  void Visit(const char* key, T* value, Presence presence) {
    if (presence == Presence::kRequired && !reader_.Has(key)) reader_.GetString(key);  // throws
    Visit(key, value);
  }
  // A fixed-size vector of finite numbers ([x, y, z]).
  template <int N>
  void Visit(const char* key, Eigen::Matrix<double, N, 1>* value) {
    if (reader_.Has(key)) *value = reader_.GetVector(key, N);
  }
  // The struct holds unit * the key's value (kRadiansPerDegree: rad in the struct, deg at
  // the key).
  void VisitScaled(const char* key, double* value, double unit) {
    *value = unit * reader_.GetDouble(key, *value / unit);
  }
  template <int N>
  void VisitScaled(const char* key, Eigen::Matrix<double, N, 1>* value, double unit) {
    if (reader_.Has(key)) *value = unit * reader_.GetVector(key, N);
  }
  // A pose {translation: [m], rpy: [rad] | rpy_deg: [deg]}; always required.
  void VisitPose(const char* key, Pose* value) { *value = reader_.GetPose(key); }
  // A nested mapping whose keys are fields of this struct: fn(archive) visits them. Keys in
  // `other_keys` are the caller's to read.
  template <typename F>
  void VisitSection(const char* key, F&& fn, Presence presence = Presence::kOptional,
                    const std::vector<std::string>& other_keys = {}) {
    if (presence == Presence::kOptional && !reader_.Has(key)) return;
    const YamlReader section = reader_.Child(key);  // required and absent: throws
    YamlKeyArchive keys;
    fn(&keys);
    keys.keys.insert(keys.keys.end(), other_keys.begin(), other_keys.end());
    section.RejectUnknownKeys(keys.keys);
    YamlReadArchive archive(section);
    fn(&archive);
  }
  // An integer in [min_value, max_value], or the word "auto" (stored as -1).
  void VisitIntOrAuto(const char* key, int* value, int min_value, int max_value,
                      const char* expected) {
    if (!reader_.Has(key) || reader_.GetString(key) == "auto") {
      if (reader_.Has(key)) *value = -1;
      return;
    }
    const int number = reader_.GetInt(key);
    if (number < min_value || number > max_value) {
      reader_.Fail(key, expected, std::to_string(number));
    }
    *value = number;
  }
  // A nested mapping, if present: its own fields, then its Validate() (reported as not
  // `expected`, e.g. "valid pose EKF options", at its key).
  template <typename T>
  void VisitChild(const char* key, T* child, const char* expected) {
    if (!reader_.Has(key)) return;
    const YamlReader section = reader_.Child(key);
    ReadYamlFields(section, child);
    section.Check("", expected, [&] { child->Validate(); });
  }

 private:
  const YamlReader& reader_;
};

// Writes the fields in declaration order: one "key: value" line each at the top, a flow
// mapping "{key: value, ...}" for a nested struct, or an indented block where the flow line
// would be longer than kMaxLine. Numbers print as FormatYamlNumber.
class YamlWriteArchive {
 public:
  static constexpr size_t kMaxLine = 100;
  explicit YamlWriteArchive(bool flow = false, int indent = 0) : flow_(flow), indent_(indent) {}
  void Visit(const char* key, const double* value) { Add(key, FormatYamlNumber(*value)); }
  void Visit(const char* key, const int* value) { Add(key, std::to_string(*value)); }
  void Visit(const char* key, const bool* value) { Add(key, *value ? "true" : "false"); }
  void Visit(const char* key, const std::string* value) { Add(key, *value); }
  template <typename Enum>
  void VisitEnum(const char* key, const Enum* value, const EnumNames<Enum>& names) {
    for (const auto& [candidate, name] : names) {
      if (candidate == *value) Add(key, name);
    }
  }
  template <typename T>
  void Visit(const char* key, T* value, Presence) {
    Visit(key, value);
  }
  template <int N>
  void Visit(const char* key, const Eigen::Matrix<double, N, 1>* value) {
    Add(key, List(*value));
  }
  void VisitScaled(const char* key, const double* value, double unit) {
    Add(key, FormatYamlNumber(*value / unit));
  }
  template <int N>
  void VisitScaled(const char* key, const Eigen::Matrix<double, N, 1>* value, double unit) {
    Add(key, List(*value / unit));
  }
  void VisitPose(const char* key, const Pose* value);
  template <typename F>
  void VisitSection(const char* key, F&& fn, Presence = Presence::kOptional,
                    const std::vector<std::string>& = {}) {
    YamlWriteArchive nested(/*flow=*/true);
    fn(&nested);
    if (flow_ || indent_ + std::string(key).size() + 2 + nested.Text().size() <= kMaxLine) {
      Add(key, nested.Text());
      return;
    }
    YamlWriteArchive block(/*flow=*/false, indent_ + 2);
    fn(&block);
    text_ += std::string(indent_, ' ') + key + ":\n" + block.Text();
  }
  // Text the caller formats itself (a key of other_keys), in declaration order.
  void Raw(const char* key, const std::string& value) { Add(key, value); }
  void VisitIntOrAuto(const char* key, const int* value, int, int, const char*) {
    Add(key, *value < 0 ? "auto" : std::to_string(*value));
  }
  template <typename T>
  void VisitChild(const char* key, T* child, const char* /*expected*/) {
    VisitSection(key, [child](auto* archive) { Serialize(archive, child); });
  }
  std::string Text() const { return flow_ ? "{" + text_ + "}" : text_; }

 private:
  static std::string List(const Eigen::VectorXd& values);
  void Add(const char* key, const std::string& value) {
    if (flow_) {
      text_ += (text_.empty() ? "" : ", ") + std::string(key) + ": " + value;
    } else {
      text_ += std::string(indent_, ' ') + key + ": " + value + "\n";
    }
  }
  bool flow_;
  int indent_;
  std::string text_;
};

// Reads `options`' declared fields from the mapping `reader`; `other_keys` are the mapping's
// keys the caller reads itself (file references, sections of other structs). Throws
// ConfigError for an unknown key or a bad value, naming the file and key.
template <typename Options>
void ReadYamlFields(const YamlReader& reader, Options* options,
                    std::vector<std::string> other_keys) {
  YamlKeyArchive keys;
  Serialize(&keys, options);
  keys.keys.insert(keys.keys.end(), other_keys.begin(), other_keys.end());
  reader.RejectUnknownKeys(keys.keys);
  YamlReadArchive archive(reader);
  Serialize(&archive, options);
}

// The declared fields as YAML lines (see YamlWriteArchive).
template <typename Options>
std::string WriteYamlFields(const Options& options) {
  YamlWriteArchive archive;
  // The write archive only reads through the pointer Serialize hands it.
  Serialize(&archive, const_cast<Options*>(&options));
  return archive.Text();
}

}  // namespace pbvs
