#include "trig.hpp"

#include <cmath>

namespace robodyn::detail {

void sin_cos(const double* x, double* s, double* c, int n) {
  for (int i = 0; i < n; ++i) {
    s[i] = std::sin(x[i]);
    c[i] = std::cos(x[i]);
  }
}

}  // namespace robodyn::detail
