// Built without vectorization: CMakeLists.txt compiles this file with EIGEN_DONT_VECTORIZE (Eigen's
// alignment pinned, so every type keeps its layout) and ROBODYN_FLAVOUR=scalar, as spatial.cpp,
// rnea.cpp and crba.cpp. Its recursions work on 3- and 6-vectors, where Eigen's two-wide packets split
// a vector differently for stores and loads and store-to-load forwarding fails (docs/architecture.md,
// "Scalar Eigen in the recursions"). Its dynamic-size matrix work goes through tree_coordinates.hpp,
// compiled vectorized.
#include "robodyn/energy.hpp"

#include "joint.hpp"

namespace robodyn {

namespace {

// T = sum_i 1/2 v_i^T I_i v_i, the velocities by the forward pass of RNEA (RBDA Table 5.1)
template <bool MultiDof, typename S>
ROBODYN_KERNEL S tree_kinetic_energy(const Model& model, DataTpl<S>& data, const detail::TreeStateTpl<S>& s) {
  S T = S(0);
  constexpr bool multi_dof = MultiDof;
  for (int i = 0; i < model.nbodies(); ++i) {
    const int p = model.parent[i];
    const TransformTpl<S>& X = detail::place_joint(model, data, i, s.q, multi_dof);
    Vector6<S>& v = data.v[i];
    v = p < 0 ? Vector6<S>::Zero() : X.apply(data.v[p]);
    v[detail::axis_index(model.joint_type[i])] += s.qd[data.idx_v[i]];
    T += 0.5 * v.dot(model.I[i] * v);
  }
  return T;
}

}  // namespace

double kinetic_energy(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd) {
  detail::check_configuration(model, q);
  detail::check_size(model, qd, "qd");
  const detail::TreeState s = detail::to_tree(model, data, q, qd.data(), nullptr);
  double T = model.has_multi_dof_joints() ? tree_kinetic_energy<true>(model, data, s) : tree_kinetic_energy<false>(model, data, s);
  // the rotors' spin: 1/2 qd^T B_m qd
  if (model.has_motors()) {
    data.tmp.noalias() = model.B_m * qd;
    T += 0.5 * qd.dot(data.tmp);
  }
  return data.kinetic = T;
}

double potential_energy(const Model& model, Data& data, const ConstVectorRef& q) {
  forward_kinematics(model, data, q);
  double U = 0.0;
  // U = -sum_i g^T (m_i p_i + R_i h_i), with m_i p_ci = m_i p_i + R_i h_i
  for (int i = 0; i < model.nbodies(); ++i)
    U -= model.gravity.dot(model.I[i].m * data.op[i] + data.oR[i] * model.I[i].h);
  return data.potential = U;
}

}  // namespace robodyn
