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
