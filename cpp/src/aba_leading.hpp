// Internal: the articulated-body algorithm on the leading bodies of a tree.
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

}  // namespace robodyn::detail
