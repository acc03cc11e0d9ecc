// Internal: numbers in error messages, at full precision.
#pragma once

#include <sstream>
#include <string>

namespace robodyn::detail {

inline std::string fmt(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

}  // namespace robodyn::detail
