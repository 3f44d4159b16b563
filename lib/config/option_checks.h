#pragma once
// The check every options struct's Validate() makes: a condition, and when it fails a
// std::invalid_argument in the project's form "WHAT: expected EXPECTED, received RECEIVED".

#include <string>

namespace pbvs {

// Throws std::invalid_argument("<what>: expected <expected>, received <received>") unless ok.
void RequireOption(bool ok, const std::string& what, const std::string& expected,
                   double received);

}  // namespace pbvs
