// The configuration space of a model with multi-dof joints (docs/math.md §1.6): the checks of q,
// and its neutral element, exponential (integrate), logarithm (difference) and normalization.
#include "robodyn/configuration.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "format.hpp"
#include "robodyn/checks.hpp"
#include "joint.hpp"
#include "lie_group.hpp"

namespace robodyn {
namespace {

// The entries of a multi-dof joint's configuration that must have unit norm: its quaternion, or
// its (cos, sin) pair, as (offset in the joint's q_j, count)
std::pair<int, int> unit_block(JointConfiguration c) {
  switch (c) {
    case JointConfiguration::FreeFlyer: return {3, 4};
    case JointConfiguration::Spherical: return {0, 4};
    default: return {2, 2};
  }
}

const char* configuration_name(JointConfiguration c) {
  switch (c) {
    case JointConfiguration::FreeFlyer: return "free-flyer";
    case JointConfiguration::Spherical: return "spherical";
    default: return "planar";
  }
}

}  // namespace

int detail::configuration_offset(const Model& model, int k) {
  return model.multi_dof_first[k] + k;
}

void detail::check_multi_dof_configuration(const Model& model, const Eigen::Ref<const VectorXd>& q) {
  if (q.size() != model.nq())
    throw std::invalid_argument("q has size " + std::to_string(q.size()) + ", expected nq = " +
                                std::to_string(model.nq()) +
                                (q.size() == model.nv() && model.nq() != model.nv() ? " (q of size nv was given)" : ""));
  for (std::size_t k = 0; k < model.multi_dof_first.size(); ++k) {
    const int first = model.multi_dof_first[k];
    const auto [offset, count] = unit_block(model.configuration[first]);
    const int at = configuration_offset(model, static_cast<int>(k)) + offset;
    const double norm = q.segment(at, count).norm();
    if (!(std::abs(norm - 1.0) <= kUnitTolerance))
      throw std::invalid_argument("q[" + std::to_string(at) + ":" + std::to_string(at + count) + "] (the " +
                                  (count == 4 ? "quaternion" : "(cos, sin)") + " of the " +
                                  configuration_name(model.configuration[first]) + " joint '" +
                                  model.multi_dof_names[k] + "') has norm " + detail::fmt(norm) +
                                  ", not 1 within 1e-6");
  }
}

namespace {

// f(first body, its offset in q) for each multi-dof joint, g(body, offset) for each 1-dof one
template <typename MultiDof, typename OneDof>
void for_each_joint(const Model& model, MultiDof&& f, OneDof&& g) {
  int iq = 0;
  for (int i = 0; i < model.nv(); ++i) {  // coordinate i is body i's, or the map's 1-dof coordinate i
    const JointConfiguration c = model.configuration[i];
    if (c == JointConfiguration::Scalar) g(i, iq);
    else if (c != JointConfiguration::Rigid) f(i, iq);
    iq += detail::joint_nq(c);
  }
}

}  // namespace

void neutral(const Model& model, VectorRef q) {
  detail::check_size("q", q.size(), model.nq());
  q.setZero();
  for_each_joint(
      model,
      [&](int i, int iq) {
        switch (model.configuration[i]) {
          case JointConfiguration::FreeFlyer: detail::neutral_free_flyer(q.data() + iq); break;
          case JointConfiguration::Spherical: detail::neutral_spherical(q.data() + iq); break;
          default: detail::neutral_planar(q.data() + iq);
        }
      },
      [](int, int) {});
}

void integrate(const Model& model, const ConstVectorRef& q, const ConstVectorRef& v, VectorRef out) {
  detail::check_configuration(model, q);
  detail::check_size(model, v, "v");
  detail::check_size("out", out.size(), model.nq());
  if (!model.has_multi_dof_joints()) {
    out = q + v;
    return;
  }
  for_each_joint(
      model,
      [&](int i, int iq) {
        const double* q_j = q.data() + iq;
        double* out_j = out.data() + iq;
        switch (model.configuration[i]) {
          case JointConfiguration::FreeFlyer: {
            // the quaternion on q's side of the sphere, as pin.integrate writes it (q_j may be out_j)
            const double quat[4] = {q_j[3], q_j[4], q_j[5], q_j[6]};
            detail::integrate_free_flyer(q_j, v.data() + i, out_j);
            if (quat[0] * out_j[3] + quat[1] * out_j[4] + quat[2] * out_j[5] + quat[3] * out_j[6] < 0.0)
              for (int c = 3; c < 7; ++c) out_j[c] = -out_j[c];
            break;
          }
          case JointConfiguration::Spherical: detail::integrate_spherical(q_j, v.data() + i, out_j); break;
          default: detail::integrate_planar(q_j, v.data() + i, out_j);
        }
      },
      [&](int i, int iq) { out[iq] = q[iq] + v[i]; });
}

void difference(const Model& model, const ConstVectorRef& q0, const ConstVectorRef& q1, VectorRef v) {
  detail::check_configuration(model, q0);
  detail::check_configuration(model, q1);
  detail::check_size("v", v.size(), model.nv());
  if (!model.has_multi_dof_joints()) {
    v = q1 - q0;
    return;
  }
  for_each_joint(
      model,
      [&](int i, int iq) {
        switch (model.configuration[i]) {
          case JointConfiguration::FreeFlyer:
            detail::difference_free_flyer(q0.data() + iq, q1.data() + iq, v.data() + i);
            break;
          case JointConfiguration::Spherical:
            detail::difference_spherical(q0.data() + iq, q1.data() + iq, v.data() + i);
            break;
          default: detail::difference_planar(q0.data() + iq, q1.data() + iq, v.data() + i);
        }
      },
      [&](int i, int iq) { v[i] = q1[iq] - q0[iq]; });
}

void normalize(const Model& model, VectorRef q) {
  detail::check_size("q", q.size(), model.nq());
  for (std::size_t k = 0; k < model.multi_dof_first.size(); ++k) {
    const auto [offset, count] = unit_block(model.configuration[model.multi_dof_first[k]]);
    const int at = detail::configuration_offset(model, static_cast<int>(k)) + offset;
    auto block = q.segment(at, count);
    const double norm = block.norm();
    if (!(norm > 0.0) || !std::isfinite(norm))
      throw std::invalid_argument("normalize: q[" + std::to_string(at) + ":" + std::to_string(at + count) +
                                  "], the " + (count == 4 ? "quaternion" : "(cos, sin)") + " of joint '" +
                                  model.multi_dof_names[k] + "', has norm " + detail::fmt(norm) +
                                  "; only a non-zero finite one normalizes");
    block /= norm;
  }
}

void dexp_inverse(const Model& model, const ConstVectorRef& theta, const ConstVectorRef& xi, VectorRef out) {
  detail::check_size(model, theta, "theta");
  detail::check_size(model, xi, "xi");
  detail::check_size("out", out.size(), model.nv());
  out = xi;
  for (int i : model.multi_dof_first) {
    const double* t = theta.data() + i;
    const double* x = xi.data() + i;
    switch (model.configuration[i]) {
      case JointConfiguration::FreeFlyer: detail::dexp_inverse_free_flyer(t, x, out.data() + i); break;
      case JointConfiguration::Spherical: detail::dexp_inverse_spherical(t, x, out.data() + i); break;
      default: detail::dexp_inverse_planar(t, x, out.data() + i);
    }
  }
}

}  // namespace robodyn
