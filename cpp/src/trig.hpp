// Internal helper: the sines and cosines of many angles at once.
#pragma once

namespace robodyn::detail {

/// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < n. trig.cpp is compiled with -ffast-math under GCC
/// (CMakeLists.txt), which evaluates the loop by glibc's vector math library (libmvec), two
/// angles per call (within 3 ulp of the scalar functions, docs/architecture.md); elsewhere by
/// the scalar functions.
void sin_cos(const double* x, double* s, double* c, int n);

}  // namespace robodyn::detail
