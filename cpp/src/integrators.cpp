#include "robodyn/integrators.hpp"

#include <algorithm>

#include "robodyn/aba.hpp"
#include "robodyn/configuration.hpp"
#include "robodyn/energy.hpp"
#include "robodyn/friction.hpp"
#include "robodyn/momentum.hpp"
#include "joint.hpp"

namespace robodyn {
namespace {

bool has_lugre(const Model& model) {
  return std::any_of(model.friction.begin(), model.friction.end(),
                     [](const JointFriction& f) { return f.kind == JointFriction::Kind::LuGre; });
}

// Throws std::invalid_argument when `what` (a friction model with states) is set on a coordinate of a
// multi-dof joint, naming the joint
void refuse_multi_dof_friction(const Model& model, const char* what) {
  for (std::size_t k = 0; k < model.multi_dof_first.size(); ++k) {
    const int first = model.multi_dof_first[k];
    const int nv = model.configuration[first] == JointConfiguration::FreeFlyer ? 6 : 3;
    for (int i = first; i < first + nv; ++i)
      if (i < static_cast<int>(model.friction.size()) && model.friction[i].kind == JointFriction::Kind::LuGre)
        throw std::invalid_argument(std::string(what) + " on the coordinate '" + model.coordinate_names[i] +
                                    "' of the multi-dof joint '" + model.multi_dof_names[k] +
                                    "' is not supported: set it on 1-dof joints only");
  }
}

}  // namespace

RigidSystem::RigidSystem(const Model& model) : RigidSystem(model, default_actuated(model)) {}

RigidSystem::RigidSystem(const Model& model, std::vector<int> actuated)
    : model_(&model), actuated_(std::move(actuated)), lugre_(has_lugre(model)), tau_(VectorXd::Zero(model.dof())),
      minus_theta_(model.nv()), dexp_(model.nv()) {
  check_actuated(model, actuated_);
  fully_actuated_ = static_cast<int>(actuated_.size()) == model.nv();
  if (lugre_) refuse_multi_dof_friction(model, "LuGre friction");
}

void RigidSystem::derivative(Data& data, const ConstVectorRef& x, const ConstVectorRef& u, VectorRef xdot) {
  const int nq = model_->nq(), N = model_->nv();
  const auto q = x.head(nq), qd = x.segment(nq, N);
  // tau = S^T u
  if (fully_actuated_)
    tau_ = u;
  else
    for (std::size_t k = 0; k < actuated_.size(); ++k) tau_[actuated_[k]] = u[static_cast<Eigen::Index>(k)];
  if (lugre_) {
    // the dynamics subtract the steady-state friction: add it back, subtract the dynamic one
    const auto z = x.segment(nq + N, N);
    tau_ += friction_torque(*model_, data, qd);
    tau_ -= lugre_friction(*model_, data, qd, z);
    xdot.segment(2 * N, N) = lugre_state_derivative(*model_, data, qd, z);
  }
  xdot.head(N) = qd;
  if (fext_)
    xdot.segment(N, N) = model_->is_tree() ? aba(*model_, data, q, qd, tau_, *fext_)
                                           : forward_dynamics(*model_, data, q, qd, tau_, *fext_);
  else
    xdot.segment(N, N) =
        model_->is_tree() ? aba(*model_, data, q, qd, tau_) : forward_dynamics(*model_, data, q, qd, tau_);
}

double RigidSystem::energy(Data& data, const ConstVectorRef& x) const {
  const int nq = model_->nq(), N = model_->nv();
  return kinetic_energy(*model_, data, x.head(nq), x.segment(nq, N)) + potential_energy(*model_, data, x.head(nq));
}

void RigidSystem::retract(const ConstVectorRef& x, const ConstVectorRef& dx, VectorRef out) const {
  if (!model_->has_multi_dof_joints()) {
    out = x + dx;
    return;
  }
  const int nq = model_->nq(), N = model_->nv(), rest = state_size() - nq;
  integrate(*model_, x.head(nq), dx.head(N), out.head(nq));
  out.tail(rest) = x.tail(rest) + dx.tail(rest);
}

void RigidSystem::dexp_inverse(const ConstVectorRef& theta, VectorRef k) {
  if (!model_->has_multi_dof_joints()) return;
  const int N = model_->nv();
  minus_theta_ = -theta.head(N);
  robodyn::dexp_inverse(*model_, minus_theta_, k.head(N), dexp_);
  k.head(N) = dexp_;
}

void RigidSystem::magnitude(const ConstVectorRef& x, VectorRef out) const {
  if (!model_->has_multi_dof_joints()) {
    out = x.cwiseAbs();
    return;
  }
  const int nq = model_->nq(), N = model_->nv();
  out.tail(out.size() - N) = x.tail(x.size() - nq).cwiseAbs();
  // coordinate i is body i's: its q entry on a 1-dof joint; a multi-dof joint's translations, 1 for its rotations
  int iq = 0;
  for (int i = 0; i < N; ++i) {
    const JointConfiguration c = model_->configuration[i];
    if (c == JointConfiguration::Scalar) {
      out[i] = std::abs(x[iq]);
    } else if (c != JointConfiguration::Rigid) {
      const int translations = c == JointConfiguration::FreeFlyer ? 3 : c == JointConfiguration::Planar ? 2 : 0;
      const int nv = c == JointConfiguration::FreeFlyer ? 6 : 3;
      for (int j = 0; j < nv; ++j) out[i + j] = j < translations ? std::abs(x[iq + j]) : 1.0;
    }
    iq += detail::joint_nq(c);
  }
}

ElasticSystem::ElasticSystem(const Model& model, const ElasticJoints& elastic)
    : model_(&model), elastic_(elastic), lugre_(has_lugre(model)), f_(VectorXd::Zero(model.dof())) {
  detail::refuse_multi_dof(model, "ElasticSystem");
  detail::check_size("the elastic model's coordinates", model.dof(), 2 * elastic.K.size());
}

void ElasticSystem::derivative(ElasticData& data, const ConstVectorRef& x, const ConstVectorRef& tau, VectorRef xdot) {
  const int n = model_->dof();  // 2N
  if (!lugre_) {
    xdot = elastic_dynamics(*model_, data, elastic_, x, tau);
    return;
  }
  // as in RigidSystem: the steady-state friction out, the dynamic one in
  const auto v = x.segment(n, n), z = x.tail(n);
  f_ = friction_torque(*model_, data.data, v);
  f_ -= lugre_friction(*model_, data.data, v, z);
  xdot.tail(n) = lugre_state_derivative(*model_, data.data, v, z);
  xdot.head(2 * n) = elastic_dynamics(*model_, data, elastic_, x.head(2 * n), tau, f_);
}

double ElasticSystem::energy(ElasticData& data, const ConstVectorRef& x) const {
  return elastic_energy(*model_, data, elastic_, x.head(2 * model_->dof()));
}

MomentumSystem::MomentumSystem(const Model& model) : model_(&model), zero_(VectorXd::Zero(model.dof())) {
  detail::refuse_multi_dof(model, "the momentum form");
}

void MomentumSystem::derivative(Data& data, const ConstVectorRef& x, const ConstVectorRef& tau, VectorRef xdot) {
  const int N = model_->dof();
  xdot = momentum_dynamics(*model_, data, x.head(N), x.segment(N, N), tau);
}

double MomentumSystem::energy(Data& data, const ConstVectorRef& x) const {
  const int N = model_->dof();
  const VectorXd& qd_pd = momentum_dynamics(*model_, data, x.head(N), x.segment(N, N), zero_);
  return 0.5 * x.segment(N, N).dot(qd_pd.head(N)) + potential_energy(*model_, data, x.head(N));
}

template class RungeKutta4<RigidSystem>;
template class RungeKutta4<ElasticSystem>;
template class RungeKutta4<MomentumSystem>;
template class DormandPrince5<RigidSystem>;
template class DormandPrince5<ElasticSystem>;
template class DormandPrince5<MomentumSystem>;

}  // namespace robodyn
