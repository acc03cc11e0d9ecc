// Kinetic and potential energy.
#pragma once

#include "robodyn/kinematics.hpp"

namespace robodyn {

/// T = 1/2 qd^T M(q) qd, summed body by body. O(N).
double kinetic_energy(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd);

/// U(q) = -sum_i m_i g^T p_ci (zero at the base origin). O(N).
double potential_energy(const Model& model, Data& data, const ConstVectorRef& q);

}  // namespace robodyn
