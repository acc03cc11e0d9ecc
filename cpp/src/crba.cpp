#include "robodyn/crba.hpp"

#include "joint.hpp"

namespace robodyn {
namespace {

// S_p^T X^T F, the component of the force F carried to the parent's axes that joint p
// carries (k = 2: revolute, k = 5: prismatic), without the rest of X^T F
double transposed_component(const Transform& X, const Vector6d& F, int k) {
  const Matrix3d& E = X.E;
  const Vector3d f = F.tail<3>();
  if (k == 5) return E.col(2).dot(f);
  return E.col(2).dot(F.head<3>()) + X.r.x() * E.col(1).dot(f) - X.r.y() * E.col(0).dot(f);
}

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
    if (p >= 0) data.Ic[p].add_transformed(data.Ic[i], data.X_up[i]);
    // F = Ic_i S_i, carried down the path to the base: M_ij = S_j^T F; the last step, into a
    // root body j, computes S_j^T X^T F alone
    const int k = detail::axis_index(model.joint_type[i]);
    Vector6d F = data.Ic[i].column(k);
    M(i, i) = F[k];
    for (int j = i; model.parent[j] >= 0;) {
      const int pj = model.parent[j];
      const int kp = detail::axis_index(model.joint_type[pj]);
      if (model.parent[pj] < 0) {
        M(i, pj) = M(pj, i) = transposed_component(data.X_up[j], F, kp);
        break;
      }
      F = data.X_up[j].apply_transpose(F);
      M(i, pj) = M(pj, i) = F[kp];
      j = pj;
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
