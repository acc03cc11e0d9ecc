// Forward dynamics with stiction (Karnopp-type), the coupled stuck set solved exactly.
#pragma once

#include "robodyn/kinematics.hpp"

namespace robodyn {

/// qdd = (M + B_m)^-1 (tau - c - g - tau_f) with Karnopp-type stiction (docs/math.md §2). A
/// coordinate with friction whose speed |qd_i| is below `velocity_threshold` is at rest: it
/// stays stuck (qdd_i = 0) while the friction that holds it lies within its break-away levels
/// [-F_S-, F_S+] (the breakaway level F_S when set, else the Coulomb level of each direction);
/// otherwise it breaks away against friction at that level. The other coordinates move with
/// their friction as configured (friction_torque; LuGre in its steady state). Inside the band
/// the viscous and Stribeck terms are not applied: the coordinate counts as at rest.
///
/// The coordinates at rest R are coupled through M: with their friction f_R, qdd = M^-1 (b - f_R)
/// (b = tau - c - g - moving friction), and the stick/slip conditions are the optimality
/// conditions of min_f 1/2 (b - f)^T M^-1 (b - f) over the box of break-away levels, a strictly
/// convex QP: the solution is unique. A primal active-set iteration on the stuck set finds it
/// exactly, each step one Cholesky factorization of M with the stuck coordinates held (O(N^3)).
///
/// Results: data.qdd, data.tau_f (the friction acting, holding friction included) and
/// data.stick. Throws std::invalid_argument for a negative threshold, std::domain_error when M
/// is not positive definite.
const VectorXd& forward_dynamics_stiction(const Model& model, Data& data, const ConstVectorRef& q,
                                          const ConstVectorRef& qd, const ConstVectorRef& tau,
                                          double velocity_threshold);

}  // namespace robodyn
