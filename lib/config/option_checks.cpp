#include "config/option_checks.h"

#include <sstream>
#include <stdexcept>

namespace pbvs {

void RequireOption(bool ok, const std::string& what, const std::string& expected,
                   double received) {
  if (ok) return;
  std::ostringstream msg;
  msg << what << ": expected " << expected << ", received " << received;
  throw std::invalid_argument(msg.str());
}

}  // namespace pbvs
