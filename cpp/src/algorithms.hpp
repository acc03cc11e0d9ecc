// Internal entry points that algorithms share: ABA on leading bodies, the nonlinear effects on
// bodies already placed, and the tree-sparse factorization of M.
#pragma once

#include "robodyn/data.hpp"
#include "robodyn/model.hpp"

namespace robodyn::detail {

/// qdd of bodies 0..nbodies-1 of a tree (a subtree, since parent[i] < i) by ABA, given that
/// every later body hangs from the base in a branch of its own: the fixed base decouples them.
/// q, qd and tau hold all coordinates; data.qdd's first nbodies entries are written, and
/// data.tau_f holds the friction of all coordinates when the model has friction.
void aba_leading(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                 const ConstVectorRef& tau, int nbodies);

/// nonlinear_effects into data.nle with the joint transforms data.X_up of the same q already in
/// place (crba just ran): the joints are not placed again.
void nonlinear_effects_placed(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd);

/// M = L^T D L on a tree (model.is_tree()): L unit lower triangular with L_ki != 0 only where i
/// is an ancestor of k, so no fill-in (RBDA §6.5, LTDL). data.M_ldl holds L below the diagonal
/// and D on it. Throws std::domain_error unless M is positive definite.
void factor_tree(const Model& model, Data& data);

/// X <- M^-1 X for every column of X, by the factor of factor_tree.
template <typename Matrix>
void solve_tree(const Model& model, const Data& data, Matrix& X) {
  const MatrixXd& L = data.M_ldl;
  const int n = model.nbodies();
  for (int k = n - 1; k >= 0; --k)  // L^T Y = X, from the leaves
    for (int i = model.parent[k]; i >= 0; i = model.parent[i]) X.row(i) -= L(k, i) * X.row(k);
  for (int k = 0; k < n; ++k) X.row(k) /= L(k, k);
  for (int k = 0; k < n; ++k)  // L X = Y, from the base
    for (int i = model.parent[k]; i >= 0; i = model.parent[i]) X.row(k) -= L(k, i) * X.row(i);
}

}  // namespace robodyn::detail
