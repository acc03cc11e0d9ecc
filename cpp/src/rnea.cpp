// Built without vectorization: CMakeLists.txt compiles this file with EIGEN_DONT_VECTORIZE (Eigen's
// alignment pinned, so every type keeps its layout) and ROBODYN_FLAVOUR=scalar, as spatial.cpp,
// crba.cpp and energy.cpp. Its recursions work on 3- and 6-vectors, where Eigen's two-wide packets
// split a vector differently for stores and loads and store-to-load forwarding fails
// (docs/architecture.md, "Scalar Eigen in the recursions"). Its dynamic-size matrix work goes through
// tree_coordinates.hpp, compiled vectorized.
#include "robodyn/rnea.hpp"

#include "algorithms.hpp"
#include "external_forces.hpp"
#include "joint.hpp"
#include "robodyn/friction.hpp"

namespace robodyn {
namespace {

// The body forces less the external wrenches on each body, in its internal frame (the joints
// placed in data.X_up); the bodies are placed in the base first when a wrench is in base axes
template <typename S>
ROBODYN_OUT_OF_LINE void subtract_external_forces(const Model& model, DataTpl<S>& data, const ExternalForces& fext) {
  if (detail::needs_base_placement(model, fext))
    for (int i = 0; i < model.nbodies(); ++i) detail::place_in_base(model, data, i, data.X_up[i]);
  for (const ExternalForce& e : fext) {
    const int body = model.frames[e.frame].body;
    if (body >= 0) data.f[body] -= detail::force_in_body(model, data, e);
  }
}

// Newton-Euler passes over the tree writing joint forces into `tau` (RBDA Table 5.1), each joint
// placed at s.q from its sine and cosine (detail::joint_sin_cos). A null qd or qdd stands for
// zero; `with_gravity` gives the base the acceleration -g; the wrenches `fext` (null: none) act
// on the bodies (docs/math.md, "External forces").
template <bool MultiDof, typename S>
inline void newton_euler(const Model& model, DataTpl<S>& data, const detail::TreeStateTpl<S>& s, bool with_gravity,
                         const ExternalForces* fext, VectorX<S>& tau) {
  const Vector6<S> a0 = with_gravity ? detail::base_acceleration<S>(model) : Vector6<S>::Zero();
  const S* qd = s.qd;
  const S* qdd = s.qdd;
  constexpr bool multi_dof = MultiDof;
  // forward pass: velocities, accelerations, body forces
  for (int i = 0; i < model.nbodies(); ++i) {
    const int p = model.parent[i];
    const int k = detail::axis_index(model.joint_type[i]);
    const int iv = data.idx_v[i];
    TransformTpl<S>& X = data.X_up[i];
    detail::joint_transform_at(model, data, i, s.q, multi_dof, X);
    Vector6<S>& v = data.v[i];
    Vector6<S>& a = data.a[i];
    if (p < 0) {
      v.setZero();
      a = X.apply(a0);
    } else {
      v = X.apply(data.v[p]);
      a = X.apply(data.a[p]);
    }
    if (qd) {
      a += detail::cross_joint(v, k, qd[iv]);  // v_parent x vJ, since vJ x vJ = 0
      v[k] += qd[iv];
    }
    if (qd && multi_dof && detail::ends_multi_dof(model, i)) a += detail::multi_dof_bias(model, i, qd, qd);
    if (qdd) a[k] += qdd[iv];
    const Inertia& I = model.I[i];
    data.f[i] = I * a;
    if (qd) data.f[i] += cross_force(v, I * v);
  }
  if (fext) subtract_external_forces(model, data, *fext);
  // backward pass: joint torques, forces handed to the parents
  for (int i = model.nbodies() - 1; i >= 0; --i) {
    tau[data.idx_v[i]] = data.f[i][detail::axis_index(model.joint_type[i])];
    const int p = model.parent[i];
    if (p >= 0) data.f[p] += data.X_up[i].apply_transpose(data.f[i]);
  }
}

// The tree's gravity torques into `g`: Newton-Euler with v = 0 and qdd = 0, where every body
// accelerates at a_i = [0; -g] (in its own axes), so the force that joint i carries is the
// gravity wrench of its subtree, [h x a_i; m a_i], from the subtree's mass m and first moment h.
template <bool MultiDof, typename S>
void tree_gravity(const Model& model, DataTpl<S>& data, const S* q, VectorX<S>& g) {
  const int n = model.nbodies();
  constexpr bool multi_dof = MultiDof;
  // forward pass: the base's -g in each body's axes; each subtree starts with its own body
  for (int i = 0; i < n; ++i) {
    const int p = model.parent[i];
    const TransformTpl<S>& X = detail::place_joint(model, data, i, q, multi_dof);
    data.a[i].template head<3>().setZero();
    const Vector3<S> a_p = p < 0 ? Vector3<S>(-model.gravity) : Vector3<S>(data.a[p].template tail<3>());
    data.a[i].template tail<3>() = X.E * a_p;
    data.Ic[i].m = model.I[i].m;
    data.Ic[i].h = model.I[i].h;
  }
  // backward pass: joint torques; (m, h) of the subtree handed to the parent, h_p += E^T h + m r
  for (int i = n - 1; i >= 0; --i) {
    const Vector3<S> a = data.a[i].template tail<3>();
    const InertiaTpl<S>& C = data.Ic[i];
    g[data.idx_v[i]] = model.joint_type[i] == JointType::Revolute ? C.h.x() * a.y() - C.h.y() * a.x() : C.m * a.z();
    const int p = model.parent[i];
    if (p < 0) continue;
    const TransformTpl<S>& X = data.X_up[i];
    data.Ic[p].m += C.m;
    data.Ic[p].h.noalias() += X.E.transpose() * C.h + C.m * X.r;
  }
}

// T^T tau_tree(q, qd, qdd) into `out` (N): the rigid-body terms in the coordinates q, from the
// joints' sines and cosines at q, less those of the wrenches fext (null: none)
void forces_from_sin_cos(const Model& model, Data& data, const ConstVectorRef& q, const double* qd,
                         const double* qdd, bool with_gravity, const ExternalForces* fext, VectorXd& out) {
  const detail::TreeState s = detail::to_tree(model, data, q, qd, qdd);
  VectorXd& tau = model.has_coordinate_map() ? data.tau_tree : out;
  if (model.has_multi_dof_joints())
    newton_euler<true>(model, data, s, with_gravity, fext, tau);
  else
    newton_euler<false>(model, data, s, with_gravity, fext, tau);
  if (model.has_coordinate_map()) detail::forces_from_tree(model, data.tau_tree, out);
}

// The same with the sines and cosines taken first
void rigid_forces(const Model& model, Data& data, const ConstVectorRef& q, const double* qd, const double* qdd,
                  bool with_gravity, const ExternalForces* fext, VectorXd& out) {
  detail::joint_sin_cos(model, data, q);
  forces_from_sin_cos(model, data, q, qd, qdd, with_gravity, fext, out);
}

// rnea with the wrenches fext (null: none)
const VectorXd& inverse_dynamics(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                                 const ConstVectorRef& qdd, const ExternalForces* fext) {
  detail::check_configuration(model, q);
  detail::check_size(model, qd, "qd");
  detail::check_size(model, qdd, "qdd");
  rigid_forces(model, data, q, qd.data(), qdd.data(), true, fext, data.tau);
  if (model.has_motors()) data.tau.noalias() += model.B_m * qdd;
  if (model.has_friction()) data.tau += friction_torque(model, data, qd);
  return data.tau;
}

}  // namespace

const VectorXd& rnea(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                     const ConstVectorRef& qdd) {
  return inverse_dynamics(model, data, q, qd, qdd, nullptr);
}

const VectorXd& rnea(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                     const ConstVectorRef& qdd, const ExternalForces& fext) {
  detail::check_external_forces(model, fext);
  return inverse_dynamics(model, data, q, qd, qdd, fext.empty() ? nullptr : &fext);
}

const VectorXd& gravity_torque(const Model& model, Data& data, const ConstVectorRef& q) {
  detail::check_configuration(model, q);
  const detail::TreeState s = detail::to_tree(model, data, q, nullptr, nullptr);
  VectorXd& g = model.has_coordinate_map() ? data.tau_tree : data.g;
  if (model.has_multi_dof_joints())
    tree_gravity<true>(model, data, s.q, g);
  else
    tree_gravity<false>(model, data, s.q, g);
  if (model.has_coordinate_map()) detail::forces_from_tree(model, data.tau_tree, data.g);
  return data.g;
}

const VectorXd& coriolis(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd) {
  detail::check_configuration(model, q);
  detail::check_size(model, qd, "qd");
  rigid_forces(model, data, q, qd.data(), nullptr, false, nullptr, data.c);
  return data.c;
}

const VectorXd& nonlinear_effects(const Model& model, Data& data, const ConstVectorRef& q,
                                  const ConstVectorRef& qd) {
  detail::check_configuration(model, q);
  detail::check_size(model, qd, "qd");
  rigid_forces(model, data, q, qd.data(), nullptr, true, nullptr, data.nle);
  return data.nle;
}

namespace detail {

void nonlinear_effects_from_sin_cos(const Model& model, Data& data, const ConstVectorRef& q,
                                    const ConstVectorRef& qd, const ExternalForces* fext) {
  check_size(model, qd, "qd");
  forces_from_sin_cos(model, data, q, qd.data(), nullptr, true, fext, data.nle);
}

}  // namespace detail

}  // namespace robodyn
