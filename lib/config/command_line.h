#pragma once
// A small command-line parser shared by every process: `--name value`, `--name=value`,
// boolean `--name`, positional arguments, and a clear error for anything unknown. A separate
// value may not start with "--" (a forgotten value); `--name=--value` passes one that does.

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace pbvs {

class CommandLineError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Parses text (the value of --flag, or one item of it) as a finite number. Throws
// CommandLineError "--flag: expected a number, received 'text'".
double ParseNumber(const std::string& flag, const std::string& text);
// Comma-separated finite numbers ("0.1,-0.3,2"), each as ParseNumber.
std::vector<double> ParseNumberList(const std::string& flag, const std::string& text);

class CommandLine {
 public:
  // `value_flags` take a value, `switch_flags` do not (names without the leading --).
  CommandLine(int argc, const char* const* argv, const std::vector<std::string>& value_flags,
              const std::vector<std::string>& switch_flags);

  bool Has(const std::string& flag) const;
  std::string Get(const std::string& flag, const std::string& default_value) const;
  // Parses an integer; throws CommandLineError "--flag: expected ..., received ...".
  int GetInt(const std::string& flag, int default_value, int min_value) const;
  // Parses a finite number; throws CommandLineError "--flag: expected a number, received ...".
  double GetDouble(const std::string& flag, double default_value) const;
  // The same, also refusing a value below min_value: "--flag: expected a number >= min, ...".
  double GetDouble(const std::string& flag, double default_value, double min_value) const;
  const std::vector<std::string>& positional() const { return positional_; }
  // Throws CommandLineError "--flag needs --needed" for the first of `flags` given without
  // `needed` (e.g. --out without --replay LOG); `needed` names it as the usage does.
  void RequireWith(const std::vector<std::string>& flags, const std::string& needed_flag,
                   const std::string& needed) const;
  // Throws CommandLineError "unexpected argument 'x'" if there is any positional argument.
  void RequireNoPositional() const;

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
};

}  // namespace pbvs
