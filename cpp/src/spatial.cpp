#include "robodyn/spatial.hpp"

namespace robodyn {

Inertia& Inertia::add_transformed(const Inertia& Y, const Transform& X) {
  const Matrix3d& E = X.E;
  const Vector3d& r = X.r;
  const Vector3d Eh = E.transpose() * Y.h;
  const Vector3d h_a = Eh + Y.m * r;
  const Matrix3d IE = Y.I * E;
  // E^T I E - skew(Eh) skew(r) - skew(r) skew(h_a), by skew(a) skew(b) = b a^T - (a . b) 1:
  // symmetric, each pair of entries computed once
  const double d = r.dot(Eh + h_a);
  for (int a = 0; a < 3; ++a)
    for (int b = a; b < 3; ++b) {
      const double v = E.col(a).dot(IE.col(b)) - r[a] * Eh[b] - h_a[a] * r[b] + (a == b ? d : 0.0);
      I(a, b) += v;
      if (a != b) I(b, a) += v;
    }
  h += h_a;
  m += Y.m;
  return *this;
}

}  // namespace robodyn
