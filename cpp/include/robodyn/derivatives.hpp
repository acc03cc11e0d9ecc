// First-order derivatives of the dynamics and the linearization of docs/math.md §4: dtau/dq and
// dtau/dqd of the inverse dynamics by the recursion of Carpentier & Mansard ("Analytical
// derivatives of rigid body dynamics algorithms", RSS 2018), the gravity Jacobian G = dg/dq,
// the derivatives of forward dynamics, and A, B of the linearized state equation.
#pragma once

#include "robodyn/kinematics.hpp"

namespace robodyn {

/// dtau/dq and dtau/dqd of rnea (references into Data).
struct InverseDynamicsDerivatives {
  const MatrixXd& dtau_dq;
  const MatrixXd& dtau_dqd;
};

/// dqdd/dq, dqdd/dqd and dqdd/dtau of forward dynamics (references into Data).
struct ForwardDynamicsDerivatives {
  const MatrixXd& dqdd_dq;
  const MatrixXd& dqdd_dqd;
  const MatrixXd& dqdd_dtau;
};

/// The linearized state equation d(dx)/dt = A dx + B du, x = [q, qd] (references into Data).
struct Linearization {
  const MatrixXd& A;  // 2N x 2N
  const MatrixXd& B;  // 2N x N
};

/// dtau/dq and dtau/dqd (N x N) of tau = rnea(q, qd, qdd), the whole model: the rigid-body terms
/// by one forward and one backward pass in base coordinates (Carpentier & Mansard, RSS 2018),
/// d/dq = T^T (d/dq_tree) T behind a coordinate map, the motors' constant B_m adding nothing, and
/// the friction slopes friction_derivative(qd_i) on the diagonal of dtau/dqd (the Coulomb step of
/// sgn at qd_i = 0 left out, see friction.hpp). dtau/dqdd = M + B_m is crba. O(N * depth) <= O(N^2).
InverseDynamicsDerivatives rnea_derivatives(const Model& model, Data& data, const ConstVectorRef& q,
                                            const ConstVectorRef& qd, const ConstVectorRef& qdd);

/// G(q) = dg/dq (N x N), the gravity Jacobian (the backward pass of rnea_derivatives with qd =
/// qdd = 0). O(N * depth).
const MatrixXd& gravity_jacobian(const Model& model, Data& data, const ConstVectorRef& q);

/// dc/dq (C1 of the linearization, docs/math.md §4.3) and dc/dqd (N x N) of the Coriolis and centrifugal vector c(q, qd)
/// (rigid-body terms, gravity and friction off), into data.dc_dq and data.dc_dqd. O(N * depth).
InverseDynamicsDerivatives coriolis_derivatives(const Model& model, Data& data, const ConstVectorRef& q,
                                                const ConstVectorRef& qd);

/// The derivatives of qdd = forward_dynamics(q, qd, tau), by implicit differentiation of the
/// inverse dynamics at that qdd: dqdd/dq = -M^-1 dtau/dq, dqdd/dqd = -M^-1 dtau/dqd, dqdd/dtau =
/// M^-1 (M including B_m; CRBA + Cholesky, every model). O(N^3) for the solves. Throws
/// std::domain_error when M is not positive definite.
ForwardDynamicsDerivatives forward_dynamics_derivatives(const Model& model, Data& data, const ConstVectorRef& q,
                                                        const ConstVectorRef& qd, const ConstVectorRef& tau);

/// The linearization of M(q) qdd + c + g + tau_f = u along (q, qd, qdd) (docs/math.md §4.3):
/// M dqdd + C2 dqd + D dq = du with D = dtau/dq, C2 = dtau/dqd, hence
/// A = [[0, I], [-M^-1 D, -M^-1 C2]], B = [[0], [M^-1]]. At an equilibrium (q_e, 0, 0) D = G and,
/// without friction, C2 = 0. With multi-dof joints the state deviation is [dq; dqd] in the tangent
/// space, q = q_d (+) dq, and the upper left block is -ad(qd_j) on each such joint (docs/math.md
/// §4.3). O(N^3). Throws std::domain_error when M is not positive definite.
Linearization linearize(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                        const ConstVectorRef& qdd);

}  // namespace robodyn
