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
// VisitChild, enumerations VisitEnum with their names, lists of mappings VisitSequence. A
// field's own range goes beside it (VisitChecked: the key, what is expected, the test), so
// the error names the key; checks that span fields stay in the loader. The archives only
// ever see the fields through these calls, so a key cannot be read without being checked
// and written.

#include <cstdint>
#include <optional>
#include <sstream>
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
  void VisitEnum(const char* key, Enum*, const EnumNames<Enum>&,
                 Presence = Presence::kOptional) {
    keys.push_back(key);
  }
  template <typename Enum>
  void VisitEnumList(const char* key, std::vector<Enum>*, const EnumNames<Enum>&) {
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
  void VisitPose(const char* key, Pose*, Presence = Presence::kRequired) { keys.push_back(key); }
  template <typename F>
  void VisitSection(const char* key, F&&, Presence = Presence::kOptional,
                    const std::vector<std::string>& = {}) {
    keys.push_back(key);
  }
  template <typename T, typename Ok>
  void VisitChecked(const char* key, T*, const char*, Ok&&, Presence = Presence::kOptional) {
    keys.push_back(key);
  }
  template <typename T>
  void VisitSequence(const char* key, std::vector<T>*, Presence = Presence::kOptional) {
    keys.push_back(key);
  }
  template <typename T>
  void VisitRange(const char* key, T*, T*, const char* = "") {
    keys.push_back(key);
  }
  void Note(const char*, const std::string&) {}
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
  // A seed: an integer >= 0 in the file.
  void Visit(const char* key, uint64_t* value) {
    const int number = reader_.GetInt(key, static_cast<int>(*value));
    if (number < 0) reader_.Fail(key, "an integer >= 0", std::to_string(number));
    *value = static_cast<uint64_t>(number);
  }
  template <typename Enum>
  void VisitEnum(const char* key, Enum* value, const EnumNames<Enum>& names,
                 Presence presence = Presence::kOptional) {
    if (presence == Presence::kOptional && !reader_.Has(key)) return;
    *value = EnumNamed(key, reader_.GetString(key), names);  // required and absent: throws
  }
  // A comma-separated list of names ("ellipse, cone"); present, it replaces the default.
  template <typename Enum>
  void VisitEnumList(const char* key, std::vector<Enum>* values, const EnumNames<Enum>& names) {
    if (!reader_.Has(key)) return;
    values->clear();
    std::stringstream list(reader_.GetString(key));
    for (std::string name; std::getline(list, name, ',');) {
      name.erase(0, name.find_first_not_of(' '));
      name.erase(name.find_last_not_of(' ') + 1);
      values->push_back(EnumNamed(key, name, names));
    }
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
  // A pose {translation: [m], rpy: [rad] | rpy_deg: [deg]}, required unless said otherwise.
  void VisitPose(const char* key, Pose* value, Presence presence = Presence::kRequired) {
    if (presence == Presence::kRequired || reader_.Has(key)) *value = reader_.GetPose(key);
  }
  // A number with its own range: ok(value) must hold (for the default too), else the error
  // names the key, `expected` and the value.
  template <typename T, typename Ok>
  void VisitChecked(const char* key, T* value, const char* expected, Ok&& ok,
                    Presence presence = Presence::kOptional) {
    Visit(key, value, presence);
    if (!ok(*value)) reader_.Fail(key, expected, FormatValue(*value));
  }
  // A list of mappings, each read by its element's Serialize (unknown keys refused per
  // element, whose errors name "key[i]"). Present, it replaces the default list.
  template <typename T>
  void VisitSequence(const char* key, std::vector<T>* values,
                     Presence presence = Presence::kOptional) {
    if (presence == Presence::kOptional && !reader_.Has(key)) return;
    std::vector<T> read;
    for (const YamlReader& item : reader_.Sequence(key)) {  // required and absent: throws
      T value;
      ReadYamlFields(item, &value);
      read.push_back(std::move(value));
    }
    *values = std::move(read);
  }
  // A [min, max] pair into two fields (min <= max is the options' Validate()).
  void VisitRange(const char* key, double* min_value, double* max_value) {
    if (!reader_.Has(key)) return;
    const Eigen::VectorXd v = reader_.GetVector(key, 2);
    *min_value = v[0];
    *max_value = v[1];
  }
  void VisitRange(const char* key, int* min_value, int* max_value,
                  const char* expected = "[min, max]") {
    if (!reader_.Has(key)) return;
    const std::vector<int> v = reader_.GetIntList(key);
    if (v.size() != 2) reader_.Fail(key, expected, std::to_string(v.size()) + " values");
    *min_value = v[0];
    *max_value = v[1];
  }
  // Text for the echo only (a derived value): nothing to read.
  void Note(const char*, const std::string&) {}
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
  // An optional struct: set (from its defaults) only if the key is there.
  template <typename T>
  void VisitChild(const char* key, std::optional<T>* child, const char* expected) {
    if (!reader_.Has(key)) return;
    child->emplace();
    VisitChild(key, &**child, expected);
  }

 private:
  template <typename Enum>
  Enum EnumNamed(const char* key, const std::string& text, const EnumNames<Enum>& names) const {
    std::string expected;
    for (size_t i = 0; i < names.size(); ++i) {
      if (text == names[i].second) return names[i].first;
      expected += (i == 0 ? "'" : i + 1 == names.size() ? " or '" : ", '") +
                  std::string(names[i].second) + "'";
    }
    reader_.Fail(key, expected, "'" + text + "'");
  }
  static std::string FormatValue(double value) { return FormatYamlNumber(value); }
  static std::string FormatValue(int value) { return std::to_string(value); }
  const YamlReader& reader_;
};

// Writes the fields in declaration order (`indent` spaces before each top-level line): one
// "key: value" line each at the top, a flow mapping "{key: value, ...}" for a nested struct,
// or an indented block where the flow line would be longer than kMaxLine. Numbers print as
// FormatYamlNumber.
class YamlWriteArchive {
 public:
  static constexpr size_t kMaxLine = 100;
  explicit YamlWriteArchive(bool flow = false, int indent = 0) : flow_(flow), indent_(indent) {}
  void Visit(const char* key, const double* value) { Add(key, FormatYamlNumber(*value)); }
  void Visit(const char* key, const int* value) { Add(key, std::to_string(*value)); }
  void Visit(const char* key, const bool* value) { Add(key, *value ? "true" : "false"); }
  void Visit(const char* key, const std::string* value) { Add(key, *value); }
  void Visit(const char* key, const uint64_t* value) { Add(key, std::to_string(*value)); }
  template <typename Enum>
  void VisitEnum(const char* key, const Enum* value, const EnumNames<Enum>& names,
                 Presence = Presence::kOptional) {
    Add(key, NameOf(*value, names));
  }
  template <typename Enum>
  void VisitEnumList(const char* key, const std::vector<Enum>* values,
                     const EnumNames<Enum>& names) {
    std::string list;
    for (const Enum& value : *values) list += (list.empty() ? "" : ", ") + NameOf(value, names);
    Add(key, list);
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
  void VisitPose(const char* key, const Pose* value, Presence = Presence::kRequired);
  template <typename T, typename Ok>
  void VisitChecked(const char* key, T* value, const char*, Ok&&, Presence = Presence::kOptional) {
    Visit(key, value);
  }
  // One flow mapping per element: "- {...}" lines in a block, "[{...}, ...]" in a flow.
  template <typename T>
  void VisitSequence(const char* key, std::vector<T>* values, Presence = Presence::kOptional) {
    std::vector<std::string> items;
    for (T& value : *values) {
      YamlWriteArchive item(/*flow=*/true);
      Serialize(&item, &value);
      items.push_back(item.Text());
    }
    if (flow_) {
      std::string list;
      for (const std::string& item : items) list += (list.empty() ? "" : ", ") + item;
      Add(key, "[" + list + "]");
      return;
    }
    text_ += std::string(indent_, ' ') + key + ":\n";
    for (const std::string& item : items) text_ += std::string(indent_ + 2, ' ') + "- " + item + "\n";
  }
  void VisitRange(const char* key, const double* min_value, const double* max_value) {
    Add(key, "[" + FormatYamlNumber(*min_value) + ", " + FormatYamlNumber(*max_value) + "]");
  }
  void VisitRange(const char* key, const int* min_value, const int* max_value,
                  const char* = "") {
    Add(key, "[" + std::to_string(*min_value) + ", " + std::to_string(*max_value) + "]");
  }
  void Note(const char* key, const std::string& text) { Add(key, text); }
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
  template <typename T>
  void VisitChild(const char* key, std::optional<T>* child, const char* expected) {
    if (child->has_value()) VisitChild(key, &**child, expected);
  }
  std::string Text() const { return flow_ ? "{" + text_ + "}" : text_; }

 private:
  static std::string List(const Eigen::VectorXd& values);
  template <typename Enum>
  static std::string NameOf(const Enum& value, const EnumNames<Enum>& names) {
    for (const auto& [candidate, name] : names) {
      if (candidate == value) return name;
    }
    return "unknown";
  }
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
// The keys Options declares, then `other_keys`: the list RejectUnknownKeys accepts.
template <typename Options>
std::vector<std::string> YamlFieldKeys(const std::vector<std::string>& other_keys = {}) {
  YamlKeyArchive keys;
  Options unused;
  Serialize(&keys, &unused);
  keys.keys.insert(keys.keys.end(), other_keys.begin(), other_keys.end());
  return keys.keys;
}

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
std::string WriteYamlFields(const Options& options, int indent = 0) {
  YamlWriteArchive archive(/*flow=*/false, indent);
  // The write archive only reads through the pointer Serialize hands it.
  Serialize(&archive, const_cast<Options*>(&options));
  return archive.Text();
}

}  // namespace pbvs
