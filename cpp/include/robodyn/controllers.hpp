// Controllers in the simulation loop: u = controller.torque(t, x), evaluated at every stage
// of the integrators. Rigid state x = [q (nq), v (nv) (, z)], elastic state x = [q, theta, qd,
// thetad]. The inputs u (nu) of a rigid robot drive its actuated coordinates: tau = S^T u.
#pragma once

#include <vector>

#include "robodyn/elastic.hpp"

namespace robodyn {

using VectorRef = Eigen::Ref<VectorXd>;

/// The actuated coordinates by default: every coordinate (indices in v) but the six of each
/// free-flyer joint, which has no actuator of its own (a floating base). A fixed-base robot is
/// fully actuated: nu = nv, S = I.
std::vector<int> default_actuated(const Model& model);

/// Throws std::invalid_argument unless `actuated` lists coordinates of the model (indices in v),
/// increasing strictly.
void check_actuated(const Model& model, const std::vector<int>& actuated);

/// S (nu x nv): the rows of the identity at the actuated coordinates, tau = S^T u.
MatrixXd selection_matrix(const Model& model, const std::vector<int>& actuated);

/// A control law tau(t, x). torque() returns a reference to the controller's own buffer and
/// allocates nothing after construction. Controllers that take a model keep a reference to it.
class Controller {
 public:
  virtual ~Controller() = default;
  virtual const VectorXd& torque(double t, const ConstVectorRef& x) = 0;
};

/// Between two samples: linear interpolation or zero-order hold (the earlier sample).
enum class Interpolation { Linear, ZeroOrderHold };

/// Samples y_k (rows of `values`, T x n) at increasing times t_k (T >= 1); held at the first
/// and last sample outside [t_0, t_{T-1}].
class SampledSignal {
 public:
  SampledSignal(const VectorXd& times, const MatrixXd& values, Interpolation interpolation = Interpolation::Linear);
  void evaluate(double t, VectorRef y) const;
  int size() const { return static_cast<int>(values_.cols()); }

 private:
  VectorXd times_;
  MatrixXd values_;
  Interpolation interpolation_;
};

/// Open loop: tau(t) from samples.
class OpenLoop : public Controller {
 public:
  OpenLoop(const VectorXd& times, const MatrixXd& tau, Interpolation interpolation = Interpolation::Linear);
  const VectorXd& torque(double t, const ConstVectorRef& x) override;

 private:
  SampledSignal tau_samples_;
  VectorXd tau_;
};

/// PD regulation: u = Kp (q_ref - q) - Kd qd (Kp, Kd: nu x nu) on the actuated coordinates.
class PD : public Controller {
 public:
  /// On x = [q (N), qd (N), ...], N = q_ref.size(): every coordinate actuated.
  PD(const MatrixXd& Kp, const MatrixXd& Kd, const VectorXd& q_ref);
  /// On the actuated coordinates of `model` (check_actuated), read from x = [q (nq), v (nv), ...]:
  /// q_ref, q and qd have nu entries. They must belong to 1-dof joints (std::invalid_argument
  /// naming the multi-dof joint otherwise). The model is not kept.
  PD(const Model& model, const std::vector<int>& actuated, const MatrixXd& Kp, const MatrixXd& Kd,
     const VectorXd& q_ref);
  const VectorXd& torque(double t, const ConstVectorRef& x) override;

 protected:
  MatrixXd Kp_, Kd_;
  VectorXd q_ref_, error_, tau_;
  Eigen::VectorXi q_index_, qd_index_;  // the actuated coordinates' positions and velocities in x
  VectorXd q_, qd_;                      // and their values

 private:
  bool diagonal_;
  VectorXd kp_, kd_;  // the diagonals, used when both gains are diagonal
};

/// PD + gravity compensation: u = Kp (q_ref - q) - Kd qd + S g(q). With Kp, Kd positive
/// definite, q_ref is globally asymptotically stable without friction (Takegaki-Arimoto) on a
/// fully actuated robot. g is that of `model`, which need not be the simulated one: an estimate
/// g_hat with the same coordinates leaves the equilibrium where Kp (q_ref - q) = g(q) - g_hat(q),
/// the offset of imperfect compensation (for a large Kp, q - q_ref ~ Kp^-1 (g_hat - g)(q_ref)).
/// On an underactuated robot (a floating base) S g only compensates the actuated coordinates.
class PDGravity : public PD {
 public:
  /// On default_actuated(model).
  PDGravity(const Model& model, const MatrixXd& Kp, const MatrixXd& Kd, const VectorXd& q_ref);
  PDGravity(const Model& model, const std::vector<int>& actuated, const MatrixXd& Kp, const MatrixXd& Kd,
            const VectorXd& q_ref);
  const VectorXd& torque(double t, const ConstVectorRef& x) override;
  /// The PD part alone, Kp (q_ref - q) - Kd qd.
  const VectorXd& feedback(double t, const ConstVectorRef& x) { return PD::torque(t, x); }
  const Model& model() const { return *model_; }
  /// True when every coordinate is actuated (S = I).
  bool fully_actuated() const { return actuated_.size() == model_->nv(); }

 private:
  const Model* model_;
  Data data_;
  Eigen::VectorXi actuated_;  // indices in v
};

/// Computed torque (feedback linearization) tracking samples of (q_d, qd_d, qdd_d):
/// tau = rnea(q, qd, qdd_d + Kd (qd_d - qd) + Kp (q_d - q)), so that the error obeys
/// e'' + Kd e' + Kp e = 0 when the model is exact. The reference is interpolated linearly.
/// `model` may be another Model than the simulated one (an estimate with the same
/// coordinates): the true qdd = M^-1 (M_hat v + h_hat - h) then differs from the outer-loop v,
/// and the error equation is driven by that difference. Models with multi-dof joints are refused
/// (std::invalid_argument): on a floating base tau = M v + h needs the base's unactuated wrench.
class ComputedTorque : public Controller {
 public:
  ComputedTorque(const Model& model, const MatrixXd& Kp, const MatrixXd& Kd, const VectorXd& times,
                 const MatrixXd& q_d, const MatrixXd& qd_d, const MatrixXd& qdd_d);
  const VectorXd& torque(double t, const ConstVectorRef& x) override;

 private:
  const Model* model_;
  Data data_;
  MatrixXd Kp_, Kd_;
  SampledSignal q_d_, qd_d_, qdd_d_;
  VectorXd q_ref_, qd_ref_, v_;
};

/// Elastic joints: PD on the motor positions with constant gravity compensation,
/// tau = g(q_ref) + Kp (theta_ref - theta) - Kd thetad, theta_ref = q_ref + K^-1 g(q_ref), so
/// that (q_ref, theta_ref) is the equilibrium (De Luca, Siciliano, Zollo 2005). `model` is
/// the 2N-coordinate elastic model; g is its link-side gravity torque.
class ElasticPD : public Controller {
 public:
  ElasticPD(const Model& model, const ElasticJoints& elastic, const MatrixXd& Kp, const MatrixXd& Kd,
            const VectorXd& q_ref);
  const VectorXd& torque(double t, const ConstVectorRef& x) override;
  const VectorXd& theta_ref() const { return theta_ref_; }

 private:
  MatrixXd Kp_, Kd_;
  VectorXd g_ref_, theta_ref_, error_, tau_;
};

/// Another controller's torque clipped to [-limit, limit] (the effort limits, > 0).
class Saturation : public Controller {
 public:
  Saturation(Controller& inner, const VectorXd& limit);
  const VectorXd& torque(double t, const ConstVectorRef& x) override;

 private:
  Controller* inner_;
  VectorXd limit_, tau_;
};

/// The effort limits of the model's N coordinates (infinite where unknown).
VectorXd effort_limits(const Model& model);

}  // namespace robodyn
