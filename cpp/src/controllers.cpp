#include "robodyn/controllers.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "robodyn/checks.hpp"
#include "robodyn/rnea.hpp"
#include "joint.hpp"

namespace robodyn {
namespace {

using detail::check_size;

void check_gain(const char* name, const MatrixXd& K, Eigen::Index N) {
  if (K.rows() != N || K.cols() != N)
    throw std::invalid_argument(std::string(name) + " is " + std::to_string(K.rows()) + " x " +
                                std::to_string(K.cols()) + ", expected " + std::to_string(N) + " x " +
                                std::to_string(N));
}

void check_gains(const MatrixXd& Kp, const MatrixXd& Kd, Eigen::Index N) {
  check_gain("Kp", Kp, N);
  check_gain("Kd", Kd, N);
}

// 0, 1, ..., n - 1 shifted by `offset`
Eigen::VectorXi range(Eigen::Index n, Eigen::Index offset = 0) {
  return Eigen::VectorXi::LinSpaced(n, static_cast<int>(offset), static_cast<int>(offset + n - 1));
}

// The entry of q that holds coordinate i, a coordinate of a 1-dof joint (else std::invalid_argument
// naming `who` and the joint)
int position_index(const Model& model, int i, const char* who) {
  if (!model.has_multi_dof_joints()) return i;
  if (model.configuration[i] != JointConfiguration::Scalar) {
    const int first = detail::joint_first_body(model, i);
    const auto k = std::find(model.multi_dof_first.begin(), model.multi_dof_first.end(), first) -
                   model.multi_dof_first.begin();
    throw std::invalid_argument(std::string(who) + " acts on coordinates of 1-dof joints; the actuated coordinate '" +
                                model.coordinate_names[i] + "' belongs to the multi-dof joint '" +
                                model.multi_dof_names[k] + "': choose other actuated coordinates");
  }
  int iq = 0;
  for (int j = 0; j < i; ++j) iq += detail::joint_nq(model.configuration[j]);
  return iq;
}

}  // namespace

std::vector<int> default_actuated(const Model& model) {
  std::vector<bool> floating(model.nv(), false);
  for (int first : model.multi_dof_first)
    if (model.configuration[first] == JointConfiguration::FreeFlyer)
      for (int c = 0; c < 6; ++c) floating[first + c] = true;
  std::vector<int> actuated;
  for (int i = 0; i < model.nv(); ++i)
    if (!floating[i]) actuated.push_back(i);
  return actuated;
}

void check_actuated(const Model& model, const std::vector<int>& actuated) {
  for (std::size_t k = 0; k < actuated.size(); ++k)
    if (actuated[k] < 0 || actuated[k] >= model.nv() || (k > 0 && actuated[k] <= actuated[k - 1]))
      throw std::invalid_argument("the actuated coordinates must be indices in [0, " + std::to_string(model.nv()) +
                                  ") increasing strictly, got " + std::to_string(actuated[k]) + " at position " +
                                  std::to_string(k));
}

MatrixXd selection_matrix(const Model& model, const std::vector<int>& actuated) {
  check_actuated(model, actuated);
  MatrixXd S = MatrixXd::Zero(static_cast<Eigen::Index>(actuated.size()), model.nv());
  for (std::size_t k = 0; k < actuated.size(); ++k) S(static_cast<Eigen::Index>(k), actuated[k]) = 1.0;
  return S;
}

SampledSignal::SampledSignal(const VectorXd& times, const MatrixXd& values, Interpolation interpolation)
    : times_(times), values_(values), interpolation_(interpolation) {
  if (times.size() < 1) throw std::invalid_argument("a sampled signal needs at least one sample");
  check_size("the sample times", times.size(), values.rows());
  for (Eigen::Index k = 1; k < times.size(); ++k)
    if (!(times[k] > times[k - 1])) throw std::invalid_argument("the sample times must increase strictly");
  if (!times.allFinite() || !values.allFinite()) throw std::invalid_argument("the samples must be finite");
}

void SampledSignal::evaluate(double t, VectorRef y) const {
  const Eigen::Index T = times_.size();
  if (t <= times_[0]) {
    y = values_.row(0).transpose();
    return;
  }
  if (t >= times_[T - 1]) {
    y = values_.row(T - 1).transpose();
    return;
  }
  // the interval [t_k, t_k+1) that holds t
  const Eigen::Index k = std::upper_bound(times_.data(), times_.data() + T, t) - times_.data() - 1;
  if (interpolation_ == Interpolation::ZeroOrderHold) {
    y = values_.row(k).transpose();
    return;
  }
  const double s = (t - times_[k]) / (times_[k + 1] - times_[k]);
  y = ((1.0 - s) * values_.row(k) + s * values_.row(k + 1)).transpose();
}

OpenLoop::OpenLoop(const VectorXd& times, const MatrixXd& tau, Interpolation interpolation)
    : tau_samples_(times, tau, interpolation), tau_(tau.cols()) {}

const VectorXd& OpenLoop::torque(double t, const ConstVectorRef&) {
  tau_samples_.evaluate(t, tau_);
  return tau_;
}

PD::PD(const MatrixXd& Kp, const MatrixXd& Kd, const VectorXd& q_ref)
    : Kp_(Kp), Kd_(Kd), q_ref_(q_ref), error_(q_ref.size()), tau_(q_ref.size()), q_index_(range(q_ref.size())),
      qd_index_(range(q_ref.size(), q_ref.size())), q_(q_ref.size()), qd_(q_ref.size()) {
  check_gains(Kp, Kd, q_ref.size());
  diagonal_ = Kp.isDiagonal(0.0) && Kd.isDiagonal(0.0);
  kp_ = Kp.diagonal();
  kd_ = Kd.diagonal();
}

PD::PD(const Model& model, const std::vector<int>& actuated, const MatrixXd& Kp, const MatrixXd& Kd,
       const VectorXd& q_ref)
    : PD(Kp, Kd, q_ref) {
  check_actuated(model, actuated);
  check_size("q_ref (one entry per actuated coordinate)", q_ref.size(), static_cast<Eigen::Index>(actuated.size()));
  for (std::size_t k = 0; k < actuated.size(); ++k) {
    q_index_[static_cast<Eigen::Index>(k)] = position_index(model, actuated[k], "PD");
    qd_index_[static_cast<Eigen::Index>(k)] = model.nq() + actuated[k];
  }
}

const VectorXd& PD::torque(double, const ConstVectorRef& x) {
  for (Eigen::Index k = 0; k < q_.size(); ++k) {
    q_[k] = x[q_index_[k]];
    qd_[k] = x[qd_index_[k]];
  }
  error_ = q_ref_ - q_;
  if (diagonal_) {  // joint by joint, the common case
    tau_ = kp_.cwiseProduct(error_) - kd_.cwiseProduct(qd_);
    return tau_;
  }
  tau_.noalias() = Kp_ * error_;
  tau_.noalias() -= Kd_ * qd_;
  return tau_;
}

PDGravity::PDGravity(const Model& model, const MatrixXd& Kp, const MatrixXd& Kd, const VectorXd& q_ref)
    : PDGravity(model, default_actuated(model), Kp, Kd, q_ref) {}

PDGravity::PDGravity(const Model& model, const std::vector<int>& actuated, const MatrixXd& Kp, const MatrixXd& Kd,
                     const VectorXd& q_ref)
    : PD(model, actuated, Kp, Kd, q_ref), model_(&model), data_(model),
      actuated_(Eigen::Map<const Eigen::VectorXi>(actuated.data(), static_cast<Eigen::Index>(actuated.size()))) {}

const VectorXd& PDGravity::torque(double t, const ConstVectorRef& x) {
  PD::torque(t, x);
  const VectorXd& g = gravity_torque(*model_, data_, x.head(model_->nq()));
  for (Eigen::Index k = 0; k < tau_.size(); ++k) tau_[k] += g[actuated_[k]];
  return tau_;
}

ComputedTorque::ComputedTorque(const Model& model, const MatrixXd& Kp, const MatrixXd& Kd, const VectorXd& times,
                               const MatrixXd& q_d, const MatrixXd& qd_d, const MatrixXd& qdd_d)
    : model_(&model), data_(model), Kp_(Kp), Kd_(Kd), q_d_(times, q_d), qd_d_(times, qd_d), qdd_d_(times, qdd_d),
      q_ref_(model.dof()), qd_ref_(model.dof()), v_(model.dof()) {
  detail::refuse_multi_dof(model, "ComputedTorque");
  check_gains(Kp, Kd, model.dof());
  check_size("the reference q_d columns", q_d.cols(), model.dof());
  check_size("the reference qd_d columns", qd_d.cols(), model.dof());
  check_size("the reference qdd_d columns", qdd_d.cols(), model.dof());
}

const VectorXd& ComputedTorque::torque(double t, const ConstVectorRef& x) {
  const Eigen::Index N = model_->dof();
  q_d_.evaluate(t, q_ref_);
  qd_d_.evaluate(t, qd_ref_);
  qdd_d_.evaluate(t, v_);
  // the outer loop: v = qdd_d + Kd (qd_d - qd) + Kp (q_d - q)
  q_ref_ -= x.head(N);
  qd_ref_ -= x.segment(N, N);
  v_.noalias() += Kd_ * qd_ref_;
  v_.noalias() += Kp_ * q_ref_;
  return rnea(*model_, data_, x.head(N), x.segment(N, N), v_);
}

ElasticPD::ElasticPD(const Model& model, const ElasticJoints& elastic, const MatrixXd& Kp, const MatrixXd& Kd,
                     const VectorXd& q_ref)
    : Kp_(Kp), Kd_(Kd), error_(q_ref.size()), tau_(q_ref.size()) {
  const Eigen::Index N = elastic.K.size();
  check_size("the elastic model's coordinates", model.dof(), 2 * N);
  check_size("q_ref", q_ref.size(), N);
  check_gains(Kp, Kd, N);
  // gravity acts on the links alone: g(q_ref) from the (q, theta) model at theta = q_ref
  Data data(model);
  VectorXd q_theta(2 * N);
  q_theta << q_ref, q_ref;
  g_ref_ = gravity_torque(model, data, q_theta).head(N);
  theta_ref_ = q_ref + g_ref_.cwiseQuotient(elastic.K);
}

const VectorXd& ElasticPD::torque(double, const ConstVectorRef& x) {
  const Eigen::Index N = tau_.size();
  error_ = theta_ref_ - x.segment(N, N);
  tau_ = g_ref_;
  tau_.noalias() += Kp_ * error_;
  tau_.noalias() -= Kd_ * x.segment(3 * N, N);
  return tau_;
}

Saturation::Saturation(Controller& inner, const VectorXd& limit) : inner_(&inner), limit_(limit), tau_(limit.size()) {
  if ((limit.array() <= 0.0).any()) throw std::invalid_argument("the torque limits must be positive");
}

const VectorXd& Saturation::torque(double t, const ConstVectorRef& x) {
  const VectorXd& tau = inner_->torque(t, x);
  check_size("the controller's torque", tau.size(), limit_.size());
  tau_ = tau.cwiseMax(-limit_).cwiseMin(limit_);
  return tau_;
}

VectorXd effort_limits(const Model& model) {
  VectorXd limit(model.dof());
  for (int i = 0; i < model.dof(); ++i) limit[i] = model.coordinate_limits[i].effort;
  return limit;
}

}  // namespace robodyn
