#include "robodyn/crba.hpp"

#include "joint.hpp"

namespace robodyn {

const MatrixXd& crba(const Model& model, Data& data, const ConstVectorRef& q) {
  detail::check_size(model, q, "q");
  const int n = model.nbodies();
  for (int i = 0; i < n; ++i) {
    data.X_up[i] = detail::joint_transform(model, i, q[i]);
    data.Ic[i] = model.I[i];
  }
  for (int i = n - 1; i >= 0; --i) {
    // composite inertia of the subtree rooted at i, handed to the parent
    const int p = model.parent[i];
    if (p >= 0) data.Ic[p] += data.Ic[i].transformed_by_transpose(data.X_up[i]);
    // F = Ic_i S_i, carried down the path to the base: M_ij = S_j^T F
    const int k = detail::axis_index(model.joint_type[i]);
    Vector6d F = data.Ic[i].column(k);
    data.M(i, i) = F[k];
    for (int j = i; model.parent[j] >= 0;) {
      F = data.X_up[j].apply_transpose(F);
      j = model.parent[j];
      data.M(i, j) = data.M(j, i) = F[detail::axis_index(model.joint_type[j])];
    }
  }
  return data.M;
}

}  // namespace robodyn
