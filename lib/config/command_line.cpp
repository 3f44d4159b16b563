#include "config/command_line.h"

#include <sstream>

#include <algorithm>
#include <cmath>

namespace pbvs {

CommandLine::CommandLine(int argc, const char* const* argv,
                         const std::vector<std::string>& value_flags,
                         const std::vector<std::string>& switch_flags) {
  auto contains = [](const std::vector<std::string>& list, const std::string& name) {
    return std::find(list.begin(), list.end(), name) != list.end();
  };
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0 || arg == "--") {
      positional_.push_back(arg);
      continue;
    }
    std::string name = arg.substr(2), value;
    const size_t equals = name.find('=');
    const bool inline_value = equals != std::string::npos;
    if (inline_value) {
      value = name.substr(equals + 1);
      name = name.substr(0, equals);
    }
    if (contains(switch_flags, name)) {
      if (inline_value) {
        throw CommandLineError("--" + name + ": expected no value, received '" + value + "'");
      }
      values_[name] = "true";
    } else if (contains(value_flags, name)) {
      if (!inline_value) {
        if (i + 1 >= argc) {
          throw CommandLineError("--" + name + ": expected a value, received nothing");
        }
        value = argv[++i];
        // "--json --quiet" forgot the file name; --json=--name still passes such a value.
        if (value.rfind("--", 0) == 0) {
          throw CommandLineError("--" + name + ": expected a value, received the option '" +
                                 value + "' (write --" + name + "=" + value + " if meant)");
        }
      }
      values_[name] = value;
    } else {
      std::string known;
      for (const auto& f : value_flags) known += " --" + f;
      for (const auto& f : switch_flags) known += " --" + f;
      throw CommandLineError("unknown option '" + arg + "': expected one of" + known);
    }
  }
}

bool CommandLine::Has(const std::string& flag) const { return values_.count(flag) > 0; }

std::string CommandLine::Get(const std::string& flag, const std::string& default_value) const {
  const auto it = values_.find(flag);
  return it == values_.end() ? default_value : it->second;
}

int CommandLine::GetInt(const std::string& flag, int default_value, int min_value) const {
  const auto it = values_.find(flag);
  if (it == values_.end()) return default_value;
  size_t used = 0;
  int value = 0;
  try {
    value = std::stoi(it->second, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != it->second.size() || value < min_value) {
    throw CommandLineError("--" + flag + ": expected an integer >= " + std::to_string(min_value) +
                           ", received '" + it->second + "'");
  }
  return value;
}

double ParseNumber(const std::string& flag, const std::string& text) {
  size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value)) {
    throw CommandLineError("--" + flag + ": expected a number, received '" + text + "'");
  }
  return value;
}

std::vector<double> ParseNumberList(const std::string& flag, const std::string& text) {
  std::vector<double> values;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');) values.push_back(ParseNumber(flag, item));
  if (values.empty()) {
    throw CommandLineError("--" + flag + ": expected numbers separated by commas, received '" +
                           text + "'");
  }
  return values;
}

void CommandLine::RequireWith(const std::vector<std::string>& flags,
                              const std::string& needed_flag, const std::string& needed) const {
  if (Has(needed_flag)) return;
  for (const std::string& flag : flags) {
    if (Has(flag)) throw CommandLineError("--" + flag + " needs " + needed);
  }
}

void CommandLine::RequireNoPositional() const {
  if (!positional_.empty()) {
    throw CommandLineError("unexpected argument '" + positional_.front() + "'");
  }
}

double CommandLine::GetDouble(const std::string& flag, double default_value) const {
  const auto it = values_.find(flag);
  return it == values_.end() ? default_value : ParseNumber(flag, it->second);
}

double CommandLine::GetDouble(const std::string& flag, double default_value,
                              double min_value) const {
  const double value = GetDouble(flag, default_value);
  if (value < min_value) {
    std::ostringstream expected;
    expected << "--" << flag << ": expected a number >= " << min_value << ", received '"
             << Get(flag, "") << "'";
    throw CommandLineError(expected.str());
  }
  return value;
}

}  // namespace pbvs
