// The time derivative of a frame Jacobian: the classical acceleration bias Jdot(q, qd) qd of a
// frame origin, and Jdot itself, in the convention of jacobian() (docs/math.md §4.4).
#pragma once

#include "robodyn/kinematics.hpp"

namespace robodyn {

/// Jdot(q, qd) qd (6): the classical acceleration [a; alpha] of the origin of `frame` at qdd = 0,
/// base coordinates, rows [linear; angular], so that [a; alpha] = J qdd + Jdot qd with J =
/// jacobian(q, frame) (Pinocchio's classical acceleration in LOCAL_WORLD_ALIGNED). A forward
/// recursion in base coordinates gives the body's spatial velocity v = [omega; v_o] and its
/// spatial acceleration at qdd = 0, a = [alpha; a_o], a_i = a_parent + (v_i x S_i) qd_i; the point
/// p then accelerates by a_o + alpha x p + omega x (v_o + omega x p). Sizes N; coordinate map
/// respected (qd_tree = T qd). O(nbodies).
const Vector6d& jdot_qd(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                        int frame);

/// jdot_qd of the end effector (Model::end_effector).
const Vector6d& jdot_qd(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd);

/// Jdot(q, qd) (6 x N), the time derivative of jacobian(q, frame) along qd: column j of the tree
/// is [dS_j/dt|lin + dS_j/dt|ang x p + S_j|ang x pdot; dS_j/dt|ang] with dS_j/dt = v_j x S_j in
/// base coordinates and pdot the frame origin's velocity; Jdot = Jdot_tree T under a coordinate
/// map. Jdot qd equals jdot_qd. O(nbodies + N depth).
const Matrix6Xd& jacobian_derivative(const Model& model, Data& data, const ConstVectorRef& q,
                                     const ConstVectorRef& qd, int frame);

/// jacobian_derivative of the end effector (Model::end_effector).
const Matrix6Xd& jacobian_derivative(const Model& model, Data& data, const ConstVectorRef& q,
                                     const ConstVectorRef& qd);

}  // namespace robodyn
