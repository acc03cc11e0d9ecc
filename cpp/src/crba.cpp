#include "robodyn/crba.hpp"

#include "joint.hpp"

namespace robodyn {
namespace {

// the tree's joint-space inertia matrix into M (tree_dof x tree_dof), RBDA Table 6.2
void tree_crba(const Model& model, Data& data, const double* q, MatrixXd& M) {
  const int n = model.nbodies();
  M.setZero();  // entries of bodies on different branches stay zero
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
    M(i, i) = F[k];
    for (int j = i; model.parent[j] >= 0;) {
      F = data.X_up[j].apply_transpose(F);
      j = model.parent[j];
      M(i, j) = M(j, i) = F[detail::axis_index(model.joint_type[j])];
    }
  }
}

}  // namespace

const MatrixXd& crba(const Model& model, Data& data, const ConstVectorRef& q) {
  detail::check_size(model, q, "q");
  const detail::TreeState s = detail::to_tree(model, data, q, nullptr, nullptr);
  if (model.has_coordinate_map()) {
    // M = T^T M_tree T
    tree_crba(model, data, s.q, data.M_tree);
    data.MT.noalias() = data.M_tree * model.T;
    data.M.noalias() = model.T.transpose() * data.MT;
  } else {
    tree_crba(model, data, s.q, data.M);
  }
  if (model.has_motors()) data.M += model.B_m;
  return data.M;
}

}  // namespace robodyn
