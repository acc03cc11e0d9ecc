// Built without vectorization: CMakeLists.txt compiles this file with EIGEN_DONT_VECTORIZE (Eigen's
// alignment pinned, so every type keeps its layout), as rnea.cpp, crba.cpp and energy.cpp. Its
// recursions work on 3- and 6-vectors, where Eigen's two-wide packets split a vector differently
// for stores and loads and store-to-load forwarding fails (docs/architecture.md,
// "Scalar Eigen in the recursions").
#include "robodyn/spatial.hpp"

#include "inertia_shift.hpp"

namespace robodyn {

Inertia& Inertia::add_transformed(const Inertia& Y, const Transform& X) {
  // Y in A's axes (E^T I E symmetric: each pair of entries once), then moved by r
  const Matrix3d& E = X.E;
  const Matrix3d IE = Y.I * E;
  Inertia Z{Y.m, E.transpose() * Y.h, Matrix3d()};
  for (int a = 0; a < 3; ++a)
    for (int b = a; b < 3; ++b) Z.I(a, b) = Z.I(b, a) = E.col(a).dot(IE.col(b));
  return detail::add_shifted(*this, Z, X.r);
}

}  // namespace robodyn
