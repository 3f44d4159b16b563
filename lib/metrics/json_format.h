#pragma once
// The two pieces every JSON report of the experiments writes by hand: numbers (null when
// not finite, so a missing figure is never a bogus 0 or an invalid "nan") and string
// literals.

#include <string>

namespace pbvs {

// `value` with 10 significant digits, or null if it is NaN or infinite.
std::string Json(double value);
// A JSON string literal: quotes, backslashes and every control character escaped.
std::string JsonString(const std::string& text);

}  // namespace pbvs
