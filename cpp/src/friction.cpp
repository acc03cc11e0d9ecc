#include "robodyn/friction.hpp"

#include <cmath>

#include "joint.hpp"

namespace robodyn {
namespace {

// sgn(v), or tanh(v / epsilon) when smoothed
double direction(const JointFriction& f, double v) {
  return f.smoothing > 0.0 ? std::tanh(v / f.smoothing) : static_cast<double>((v > 0.0) - (v < 0.0));
}

// the Coulomb level of the direction of v, raised toward F_S at low speed (Stribeck)
double sliding_level(const JointFriction& f, double v, double exponent) {
  const double Fc = v >= 0.0 ? f.coulomb_pos : f.coulomb_neg;
  if (f.breakaway <= 0.0) return Fc;
  return Fc + (f.breakaway - Fc) * std::exp(-std::pow(std::abs(v / f.stribeck_velocity), exponent));
}

bool is_lugre(const JointFriction& f) { return f.kind == JointFriction::Kind::LuGre; }

}  // namespace

double friction_torque(const JointFriction& f, double v) {
  const double exponent = is_lugre(f) ? 2.0 : f.stribeck_exponent;
  return f.viscous * v + sliding_level(f, v, exponent) * direction(f, v);
}

double friction_derivative(const JointFriction& f, double v) {
  const double exponent = is_lugre(f) ? 2.0 : f.stribeck_exponent;
  const double s = direction(f, v);
  // slope of the direction: tanh' / epsilon, or 0 for sgn (its step at v = 0 skipped)
  const double ds = f.smoothing > 0.0 ? (1.0 - s * s) / f.smoothing : 0.0;
  // slope of the Stribeck level (left out at v = 0, where s = 0 multiplies it)
  double dlevel = 0.0;
  if (f.breakaway > 0.0 && v != 0.0) {
    const double Fc = v > 0.0 ? f.coulomb_pos : f.coulomb_neg;
    const double x = std::abs(v / f.stribeck_velocity);
    dlevel = -(f.breakaway - Fc) * exponent * std::pow(x, exponent - 1.0) * std::exp(-std::pow(x, exponent)) *
             (v > 0.0 ? 1.0 : -1.0) / f.stribeck_velocity;
  }
  return f.viscous + sliding_level(f, v, exponent) * ds + dlevel * s;
}

const VectorXd& friction_torque(const Model& model, Data& data, const ConstVectorRef& qd) {
  detail::check_size(model, qd, "qd");
  data.tau_f.setZero();
  for (std::size_t i = 0; i < model.friction.size(); ++i) data.tau_f[i] = friction_torque(model.friction[i], qd[i]);
  return data.tau_f;
}

const VectorXd& lugre_state_derivative(const Model& model, Data& data, const ConstVectorRef& qd,
                                       const ConstVectorRef& z) {
  detail::check_size(model, qd, "qd");
  detail::check_size(model, z, "z");
  data.zdot.setZero();
  for (std::size_t i = 0; i < model.friction.size(); ++i) {
    const JointFriction& f = model.friction[i];
    if (!is_lugre(f)) continue;
    const double v = qd[i];
    data.zdot[i] = v - f.sigma0 * std::abs(v) * z[i] / sliding_level(f, v, 2.0);
  }
  return data.zdot;
}

const VectorXd& lugre_friction(const Model& model, Data& data, const ConstVectorRef& qd, const ConstVectorRef& z) {
  lugre_state_derivative(model, data, qd, z);
  data.tau_f.setZero();
  for (std::size_t i = 0; i < model.friction.size(); ++i) {
    const JointFriction& f = model.friction[i];
    data.tau_f[i] = is_lugre(f) ? f.sigma0 * z[i] + f.sigma1 * data.zdot[i] + f.viscous * qd[i]
                                : friction_torque(f, qd[i]);
  }
  return data.tau_f;
}

}  // namespace robodyn
