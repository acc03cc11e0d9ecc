#include "tree_coordinates.hpp"

namespace robodyn::detail {

namespace {

// q_tree from q on a model with multi-dof joints: T q + q0 on the 1-dof coordinates (each in its
// entry of q), a multi-dof joint's configuration copied (it keeps its coordinates, at the same
// offset in both; Model::set_coordinate_map)
void configurations_to_tree(const Model& model, Data& data, const Eigen::Ref<const VectorXd>& q) {
  VectorXd& x = data.tmp;  // the 1-dof coordinates at their velocity indices
  int iq = 0;
  for (int j = 0; j < model.dof(); ++j) {
    x[j] = model.configuration[j] == JointConfiguration::Scalar ? q[iq] : 0.0;
    iq += joint_nq(model.configuration[j]);
  }
  iq = 0;
  for (int i = 0; i < model.nbodies(); ++i) {
    const JointConfiguration c = model.configuration[i];
    if (c == JointConfiguration::Scalar)
      data.q_tree[iq] = model.T.row(i).dot(x) + model.q0[i];
    else
      data.q_tree.segment(iq, joint_nq(c)) = q.segment(iq, joint_nq(c));
    iq += joint_nq(c);
  }
}

}  // namespace

void map_to_tree(const Model& model, Data& data, const Eigen::Ref<const VectorXd>& q, const double* qd,
                 const double* qdd) {
  const int N = model.dof();
  if (model.has_multi_dof_joints()) {
    configurations_to_tree(model, data, q);
  } else {
    data.q_tree.noalias() = model.T * q;
    data.q_tree += model.q0;
  }
  if (qd) data.qd_tree.noalias() = model.T * Eigen::Map<const VectorXd>(qd, N);
  if (qdd) data.qdd_tree.noalias() = model.T * Eigen::Map<const VectorXd>(qdd, N);
}

void forces_from_tree(const Model& model, const VectorXd& tau_tree, VectorXd& out) {
  out.noalias() = model.T.transpose() * tau_tree;
}

void inertia_from_tree(const Model& model, Data& data) {
  data.MT.noalias() = data.M_tree * model.T;
  data.M.noalias() = model.T.transpose() * data.MT;
}

}  // namespace robodyn::detail
