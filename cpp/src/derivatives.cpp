#include "robodyn/derivatives.hpp"

#include <stdexcept>

#include "algorithms.hpp"
#include "base_frame.hpp"
#include "lie_group.hpp"
#include "robodyn/aba.hpp"
#include "robodyn/crba.hpp"
#include "robodyn/friction.hpp"

namespace robodyn {
namespace {

// B(v, I) = (v x*) I - I (v x) + (I v) xbar*, (h xbar*) m = m x* h: a body's force f = I a + v x* I v
// varies by I da + B dv (B is twice the Coriolis factor of coriolis.cpp). By 3x3 blocks, with
// W = skew(w), U = skew(u), I = [[Ib, skew(h)], [-skew(h), m]] and I v = [n; f]:
// [[W Ib - Ib W - U H - H U - skew(n), skew(w x h + m u) - skew(f)], [-skew(w x h + m u) - skew(f), 0]]
template <typename S>
Matrix6<S> body_variation(const Vector6<S>& v, const InertiaTpl<S>& I) {
  const Vector3<S> w = v.template head<3>(), u = v.template tail<3>();
  const Vector6<S> p = I * v;
  const Matrix3<S> WI = skew(w) * I.I;
  Matrix6<S> B;
  // U H + H U = h u^T + u h^T - 2 (u . h) 1, and Ib W = -(W Ib)^T
  B.template topLeftCorner<3, 3>() =
      WI + WI.transpose() - I.h * u.transpose() - u * I.h.transpose() - skew(p.template head<3>());
  B.template topLeftCorner<3, 3>().diagonal().array() += 2.0 * u.dot(I.h);
  const Matrix3<S> K = skew(w.cross(I.h) + I.m * u), F = skew(p.template tail<3>());
  B.template topRightCorner<3, 3>() = K - F;
  B.template bottomLeftCorner<3, 3>() = -K - F;
  B.template bottomRightCorner<3, 3>().setZero();
  return B;
}

// The tree's dtau/dq into dq and, when s.qd is given, dtau/dqd into *dqd (tree_dof x tree_dof), in
// base coordinates (Carpentier & Mansard, RSS 2018). Per joint j with parent p: S_j, dv_j = v_p x S_j,
// da_j = a_p x S_j + v_p x dv_j (a includes the base acceleration -g). Moving q_j turns the subtree
// of j, whose forces vary by S_j x* f + I da_j + B dv_j, so with the subtree sums Ic_i, Bc_i, F_i:
//   dtau_i/dq_j = (Ic_i S_i) . da_j + (Bc_i^T S_i) . dv_j    for j on the path from i to the base,
//   dtau_j/dq_i = S_j . (Ic_i da_i + Bc_i dv_i + S_i x* F_i)  for j strictly before i,
// and for qd_j the same with da_j -> dS_j/dt + dv_j, dv_j -> S_j (and no S_i x* F_i), dS_j/dt = v_j x
// S_j. The sub-bodies of a multi-dof joint are one joint: p is the joint's parent, v_j the velocity
// of its last body, and S_j turns with S_i (no S_i x* F_i between them; docs/math.md §1.6). The bodies have the
// spatial inertias `inertia` (internal frames: model.I, or the unit parameters of the regressor's
// derivatives). O(N * depth).
template <bool MultiDof, typename S>
void tree_derivatives(const Model& model, DataTpl<S>& data, const detail::TreeStateTpl<S>& s, bool with_gravity,
                      const std::vector<Inertia>& inertia, MatrixX<S>& dq, MatrixX<S>* dqd) {
  const int n = model.nbodies();
  const bool moving = s.qd != nullptr;
  const Vector6<S> a0 = with_gravity ? detail::base_acceleration<S>(model) : Vector6<S>::Zero();
  constexpr bool multi_dof = MultiDof;
  // forward pass: S_i, v_i, a_i, dv_i, da_i, body inertias I_i, forces f_i and B_i
  for (int i = 0; i < n; ++i) {
    const int p = model.parent[i], iv = data.idx_v[i];
    const int jp = multi_dof ? model.parent[detail::joint_first_body(model, i)] : p;  // the joint's parent
    TransformTpl<S> X;
    detail::joint_transform(model, data, i, s.q, multi_dof, X);
    detail::base_frame(model, data, i, X);
    const Vector6<S>& S_i = data.s0[i];
    const Vector6<S> v_p = jp < 0 ? Vector6<S>::Zero() : data.v[jp];
    const Vector6<S> a_p = jp < 0 ? a0 : data.a[jp];
    Vector6<S> &v = data.v[i], &a = data.a[i], &dv = data.dv_dq[i];
    dv = cross_motion(v_p, S_i);
    data.da_dq[i] = cross_motion(a_p, S_i) + cross_motion(v_p, dv);
    if (jp == p) {
      v = v_p;
      a = a_p;
    } else {  // a later sub-body of a multi-dof joint: the chain's velocity
      v = data.v[p];
      a = data.a[p];
    }
    if (moving) {
      v += S_i * s.qd[iv];
      a += dv * s.qd[iv];  // dS_i/dt qd_i, dS_i/dt = v_i x S_i = v_p x S_i
    }
    if (s.qdd) a += S_i * s.qdd[iv];
    if (multi_dof) data.sdot0[i] = dv;
    if (multi_dof && moving && detail::ends_multi_dof(model, i)) {
      detail::multi_dof_axis_rates(model, data, i);
      a = detail::multi_dof_acceleration(model, data, i, a_p, s.qd, s.qdd);
    }
    const InertiaTpl<S>& I = data.Ic[i] = inertia[i].transformed_by_transpose(TransformTpl<S>{data.oR[i].transpose(), data.op[i]});
    data.f[i] = I * a;
    if (moving) {
      data.f[i] += cross_force(v, I * v);
      data.Bc0[i] = body_variation(v, I);
    }
  }
  // backward pass: subtree sums Ic_i, Bc_i, F_i; row i along the path to the base, column i in the
  // rows of the joints before i
  dq.setZero();  // entries of joints on different branches stay zero
  if (dqd) dqd->setZero();
  // dS_j/dt + dv_j: 2 dv_j for a 1-dof joint
  auto velocity_column = [&](int j) {
    return multi_dof ? Vector6<S>(data.sdot0[j] + data.dv_dq[j]) : Vector6<S>(2.0 * data.dv_dq[j]);
  };
  for (int i = n - 1; i >= 0; --i) {
    const int p = model.parent[i], iv = data.idx_v[i];
    const Vector6<S>& S_i = data.s0[i];
    const InertiaTpl<S>& Ic = data.Ic[i];
    const Vector6<S> IS = Ic * S_i;
    const Vector6<S> BS = moving ? Vector6<S>(data.Bc0[i].transpose() * S_i) : Vector6<S>::Zero();
    Vector6<S> dF = Ic * data.da_dq[i] + cross_force(S_i, data.f[i]);
    if (moving) dF.noalias() += data.Bc0[i] * data.dv_dq[i];
    Vector6<S> dFd;
    if (dqd) {
      dFd = Ic * velocity_column(i);
      dFd.noalias() += data.Bc0[i] * S_i;
    }
    dq(iv, iv) = IS.dot(data.da_dq[i]) + BS.dot(data.dv_dq[i]);
    if (dqd) (*dqd)(iv, iv) = IS.dot(velocity_column(i)) + BS.dot(S_i);
    // the sub-bodies j >= first of i's joint: S_j turns with S_i, their rows lack S_i x* F_i
    const int first = multi_dof ? detail::joint_first_body(model, i) : i;
    Vector6<S> turned;
    if (multi_dof && first < i) turned = dF - cross_force(S_i, data.f[i]);
    for (int j = p; j >= 0; j = model.parent[j]) {
      const int jv = data.idx_v[j];
      dq(iv, jv) = IS.dot(data.da_dq[j]) + BS.dot(data.dv_dq[j]);
      dq(jv, iv) = data.s0[j].dot(multi_dof && j >= first ? turned : dF);
      if (!dqd) continue;
      (*dqd)(iv, jv) = IS.dot(velocity_column(j)) + BS.dot(data.s0[j]);
      (*dqd)(jv, iv) = data.s0[j].dot(dFd);
    }
    if (p < 0) continue;
    data.Ic[p] += Ic;
    data.f[p] += data.f[i];
    if (moving) data.Bc0[p] += data.Bc0[i];
  }
}

// out = T^T tree T
void project(const Model& model, Data& data, const MatrixXd& tree, MatrixXd& out) {
  data.dtree_T.noalias() = tree * model.T;
  out.noalias() = model.T.transpose() * data.dtree_T;
}


// A's block -ad(qd_j), column k = -[qd_j, e_k], of a joint with n velocity coordinates from `first`
template <int n, typename Bracket>
void transport_block(const ConstVectorRef& qd, int first, Bracket bracket, MatrixXd& A) {
  using V = Eigen::Matrix<double, n, 1>;
  const V w = qd.segment<n>(first);
  for (int k = 0; k < n; ++k) A.col(first + k).segment<n>(first) = -bracket(w, V::Unit(k));
}

// d(dq)/dt = dqd - [qd_j, dq_j] for the tangent deviation q = q_d (+) dq of each multi-dof joint j
// (the Lie bracket of its algebra, docs/math.md §4.3); the block is zero on 1-dof joints
void tangent_transport(const Model& model, const ConstVectorRef& qd, MatrixXd& A) {
  for (int first : model.multi_dof_first) {
    switch (model.configuration[first]) {
      case JointConfiguration::FreeFlyer: transport_block<6>(qd, first, detail::se3_bracket<double>, A); break;
      case JointConfiguration::Spherical: transport_block<3>(qd, first, detail::so3_bracket<double>, A); break;
      default: transport_block<3>(qd, first, detail::se2_bracket<double>, A);
    }
  }
}

// M(q) + B_m by CRBA and its Cholesky factor in data.llt
void factor_mass_matrix(const Model& model, Data& data, const ConstVectorRef& q) {
  data.llt.compute(crba(model, data, q));
  if (data.llt.info() != Eigen::Success)
    throw detail::not_positive_definite(q);
}

}  // namespace

void detail::rigid_derivatives(const Model& model, Data& data, const ConstVectorRef& q, const double* qd,
                               const double* qdd, bool with_gravity, const std::vector<Inertia>& inertia,
                               MatrixXd& dq, MatrixXd* dqd) {
  const detail::TreeState s = detail::to_tree(model, data, q, qd, qdd);
  const bool mapped = model.has_coordinate_map();
  MatrixXd& dq_tree = mapped ? data.dq_tree : dq;
  MatrixXd* dqd_tree = mapped && dqd ? &data.dqd_tree : dqd;
  if (model.has_multi_dof_joints())
    tree_derivatives<true>(model, data, s, with_gravity, inertia, dq_tree, dqd_tree);
  else
    tree_derivatives<false>(model, data, s, with_gravity, inertia, dq_tree, dqd_tree);
  if (!mapped) return;
  project(model, data, data.dq_tree, dq);
  if (dqd) project(model, data, data.dqd_tree, *dqd);
}

InverseDynamicsDerivatives rnea_derivatives(const Model& model, Data& data, const ConstVectorRef& q,
                                            const ConstVectorRef& qd, const ConstVectorRef& qdd) {
  detail::check_configuration(model, q);
  detail::check_size(model, qd, "qd");
  detail::check_size(model, qdd, "qdd");
  detail::rigid_derivatives(model, data, q, qd.data(), qdd.data(), true, model.I, data.dtau_dq, &data.dtau_dqd);
  for (std::size_t i = 0; i < model.friction.size(); ++i)
    data.dtau_dqd(i, i) += friction_derivative(model.friction[i], qd[i]);
  return {data.dtau_dq, data.dtau_dqd};
}

const MatrixXd& gravity_jacobian(const Model& model, Data& data, const ConstVectorRef& q) {
  detail::check_configuration(model, q);
  detail::rigid_derivatives(model, data, q, nullptr, nullptr, true, model.I, data.dg_dq, nullptr);
  return data.dg_dq;
}

InverseDynamicsDerivatives coriolis_derivatives(const Model& model, Data& data, const ConstVectorRef& q,
                                                const ConstVectorRef& qd) {
  detail::check_configuration(model, q);
  detail::check_size(model, qd, "qd");
  detail::rigid_derivatives(model, data, q, qd.data(), nullptr, false, model.I, data.dc_dq, &data.dc_dqd);
  return {data.dc_dq, data.dc_dqd};
}

ForwardDynamicsDerivatives forward_dynamics_derivatives(const Model& model, Data& data, const ConstVectorRef& q,
                                                        const ConstVectorRef& qd, const ConstVectorRef& tau) {
  forward_dynamics(model, data, q, qd, tau);  // qdd, and M's factor (tree LDL or Cholesky)
  rnea_derivatives(model, data, q, qd, data.qdd);
  // M^-1 by one solve, then two products (faster than two more solves)
  data.dqdd_dtau.setIdentity();
  if (model.is_tree())
    detail::solve_tree(model, data, data.dqdd_dtau);
  else
    data.llt.solveInPlace(data.dqdd_dtau);
  data.dqdd_dq.noalias() = -data.dqdd_dtau * data.dtau_dq;
  data.dqdd_dqd.noalias() = -data.dqdd_dtau * data.dtau_dqd;
  return {data.dqdd_dq, data.dqdd_dqd, data.dqdd_dtau};
}

Linearization linearize(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                        const ConstVectorRef& qdd) {
  rnea_derivatives(model, data, q, qd, qdd);
  factor_mass_matrix(model, data, q);
  const int N = model.dof();
  // A = [[-ad(qd), I], [-M^-1 D, -M^-1 C2]], B = [[0], [M^-1]]
  data.A_lin.topLeftCorner(N, N).setZero();
  tangent_transport(model, qd, data.A_lin);
  data.A_lin.topRightCorner(N, N).setIdentity();
  data.A_lin.bottomLeftCorner(N, N) = -data.dtau_dq;
  data.A_lin.bottomRightCorner(N, N) = -data.dtau_dqd;
  data.llt.solveInPlace(data.A_lin.bottomRows(N));
  data.B_lin.topRows(N).setZero();
  data.B_lin.bottomRows(N).setIdentity();
  data.llt.solveInPlace(data.B_lin.bottomRows(N));
  return {data.A_lin, data.B_lin};
}

}  // namespace robodyn
