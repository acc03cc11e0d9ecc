#include "robodyn/regressor.hpp"

#include <stdexcept>
#include <utility>

#include "algorithms.hpp"
#include "base_frame.hpp"
#include "robodyn/friction.hpp"

namespace robodyn {
namespace {

template <typename S>
using Matrix6x10 = Eigen::Matrix<S, 6, 10>;

// the rows and columns of the rotational inertia entry of parameters 4..9
constexpr int inertia_row[6] = {0, 0, 0, 1, 1, 2};
constexpr int inertia_col[6] = {0, 1, 2, 1, 2, 2};

// L(x) with I x = L(x) [I_xx, I_xy, I_xz, I_yy, I_yz, I_zz] for a symmetric 3x3 I
template <typename S>
Eigen::Matrix<S, 3, 6> inertia_times(const Vector3<S>& x) {
  const S o(0.0);
  Eigen::Matrix<S, 3, 6> L;
  L << x[0], x[1], x[2], o, o, o,  //
      o, x[0], o, x[1], x[2], o,   //
      o, o, x[0], o, x[1], x[2];
  return L;
}

// A(v, a) with I a + v x* I v = A pi for the parameters pi of I, v = [w; u], a = [wd; ad]
template <typename S>
Matrix6x10<S> body_regressor(const Vector6<S>& v, const Vector6<S>& a) {
  const Vector3<S> w = v.template head<3>(), u = v.template tail<3>(), wd = a.template head<3>(),
                   ad = a.template tail<3>();
  const Vector3<S> ad_w = ad + w.cross(u);  // the acceleration of the frame origin
  const Matrix3<S> W = skew(w);
  Matrix6x10<S> A = Matrix6x10<S>::Zero();
  A.template block<3, 1>(3, 0) = ad_w;  // m
  A.template block<3, 3>(0, 1) = -skew(ad_w);  // m c
  A.template block<3, 3>(3, 1) = skew(wd) + W * W;
  A.template block<3, 6>(0, 4) = inertia_times(wd) + W * inertia_times(w);  // I about the origin
  return A;
}

// ^u X_int: from the body's internal frame to its user frame
Transform to_user_frame(const Model& model, int i) {
  return Transform{model.user_frame[i].R.transpose(), model.user_frame[i].p};
}

// the spatial inertia of 10 parameters [m, m c, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz] (I about the origin)
Inertia from_parameters(const Eigen::Ref<const Eigen::Matrix<double, 10, 1>>& p) {
  Inertia I;
  I.m = p[0];
  I.h = p.segment<3>(1);
  for (int k = 0; k < 6; ++k) I.I(inertia_row[k], inertia_col[k]) = I.I(inertia_col[k], inertia_row[k]) = p[4 + k];
  return I;
}

// the same inertia in body i's internal frame
Inertia in_internal_frame(const Model& model, int i, const Inertia& user) {
  return user.transformed_by_transpose(to_user_frame(model, i));
}

// the tree's regressor into Y (tree_dof x 10 nbodies), gravity included when `with_gravity`
template <typename S>
void tree_regressor(const Model& model, DataTpl<S>& data, const detail::TreeStateTpl<S>& s, bool with_gravity,
                    MatrixX<S>& Y) {
  const int n = model.nbodies();
  const Vector6<S> a0 = with_gravity ? detail::base_acceleration<S>(model) : Vector6<S>::Zero();
  const bool multi_dof = model.has_multi_dof_joints();
  Y.setZero();  // a body moves only the joints on its path to the base
  for (int i = 0; i < n; ++i) {
    // forward pass: v_i and a_i as in RNEA, and the body frames in the base
    const int p = model.parent[i];
    const int k = detail::axis_index(model.joint_type[i]), iv = data.idx_v[i];
    const TransformTpl<S>& X = detail::place_joint(model, data, i, s.q, multi_dof);
    data.v[i] = p < 0 ? Vector6<S>::Zero() : X.apply(data.v[p]);
    data.a[i] = X.apply(p < 0 ? a0 : data.a[p]);
    Vector6<S> vJ = Vector6<S>::Zero();
    vJ[k] = s.qd[iv];
    data.a[i] += cross_motion(data.v[i], vJ);
    data.v[i] += vJ;
    if (multi_dof && detail::ends_multi_dof(model, i)) data.a[i] += detail::multi_dof_bias(model, i, s.qd, s.qd);
    data.a[i][k] += s.qdd[iv];
    detail::base_frame(model, data, i, X);
  }
  for (int j = 0; j < n; ++j) {
    // the body force f_j = I_j a_j + v_j x* I_j v_j = A pi_j in the user frame, then in base coordinates
    const TransformTpl<S> Xu = to_user_frame(model, j);
    const Matrix3<S>& oR = data.oR[j];
    const TransformTpl<S> Xu0{Xu.E * oR.transpose(), data.op[j] + oR * Xu.r};  // ^u X_0
    Matrix6x10<S> F = body_regressor(Xu.apply(data.v[j]), Xu.apply(data.a[j]));
    for (int k = 0; k < 10; ++k) F.col(k) = Xu0.apply_transpose(F.col(k));
    // every joint on the path to the base: Y_i,j = S_i^T F
    for (int i = j; i >= 0; i = model.parent[i])
      Y.template block<1, 10>(data.idx_v[i], 10 * j) = data.s0[i].transpose() * F;
  }
}

}  // namespace

const MatrixXd& regressor(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                          const ConstVectorRef& qdd) {
  detail::check_configuration(model, q);
  detail::check_size(model, qd, "qd");
  detail::check_size(model, qdd, "qdd");
  const detail::TreeState s = detail::to_tree(model, data, q, qd.data(), qdd.data());
  if (!model.has_coordinate_map()) {
    tree_regressor(model, data, s, true, data.Y);
    return data.Y;
  }
  // Y = T^T Y_tree
  tree_regressor(model, data, s, true, data.Y_tree);
  data.Y.noalias() = model.T.transpose() * data.Y_tree;
  return data.Y;
}

VectorXd inertial_parameters(const Model& model) {
  VectorXd pi(10 * model.nbodies());
  for (int i = 0; i < model.nbodies(); ++i) {
    // the internal inertia seen in the user frame: ^int X_u = (R, -R^T p)
    const Placement& U = model.user_frame[i];
    const Inertia I = model.I[i].transformed_by_transpose(Transform{U.R, -U.R.transpose() * U.p});
    pi.segment<4>(10 * i) << I.m, I.h;
    for (int k = 0; k < 6; ++k) pi[10 * i + 4 + k] = I.I(inertia_row[k], inertia_col[k]);
  }
  return pi;
}

namespace {

constexpr const char* body_parameter[10] = {"m", "mx", "my", "mz", "Ixx", "Ixy", "Ixz", "Iyy", "Iyz", "Izz"};

int friction_blocks(const RegressorColumns& columns) {
  return int(columns.viscous) + int(columns.coulomb) + int(columns.offset);
}

// the friction of coordinate i: the model's, or none (static, sgn) without friction
const JointFriction& friction_of(const Model& model, int i) {
  static const JointFriction none;
  return model.friction.empty() ? none : model.friction[static_cast<std::size_t>(i)];
}

// motor k's column Gamma_k^T (Gamma_k qdd) into y (Gamma = I without motors)
template <typename Column>
void motor_column(const Model& model, int k, const ConstVectorRef& qdd, Column&& y) {
  if (!model.has_motors()) {
    y.setZero();
    y[k] = qdd[k];
    return;
  }
  y = model.Gamma.row(k).transpose() * model.Gamma.row(k).dot(qdd);
}

// the name of motor k: the coordinate it drives alone unless an earlier motor took it, else motor<k+1>
std::string motor_name(const Model& model, int k, std::vector<bool>& taken) {
  int driven = k;
  if (model.has_motors()) {
    const auto row = model.Gamma.row(k);
    driven = -1;
    for (int j = 0; j < model.dof(); ++j)
      if (row[j] != 0.0) driven = driven == -1 ? j : -2;  // -2: more than one coordinate
  }
  if (driven < 0 || taken[static_cast<std::size_t>(driven)]) return "motor" + std::to_string(k + 1);
  taken[static_cast<std::size_t>(driven)] = true;
  return model.coordinate_names[static_cast<std::size_t>(driven)];
}

// body i's 10 parameters about its centre of mass, as add_body takes them; ModelError for values
// that no body has (not finite, a negative mass, a first moment without mass)
BodyInertia about_com(const Model& model, int i, const Eigen::Ref<const Eigen::Matrix<double, 10, 1>>& p) {
  const std::string& name = model.body_names[static_cast<std::size_t>(i)];
  if (!p.allFinite()) throw ModelError("body '" + name + "': inertial parameters must be finite");
  const Inertia user = from_parameters(p);
  if (user.m == 0.0 && !user.h.isZero(0.0))
    throw ModelError("body '" + name + "': a first moment m c without mass (m = 0)");
  const Vector3d c = user.m > 0.0 ? Vector3d(user.h / user.m) : Vector3d::Zero();
  const Matrix3d C = skew(c);
  const BodyInertia b{user.m, c, user.I + user.m * C * C};
  validate_inertia_values(name, b);
  return b;
}

}  // namespace

int motor_count(const Model& model) { return model.has_motors() ? static_cast<int>(model.Gamma.rows()) : model.dof(); }

int parameter_count(const Model& model, const RegressorColumns& columns) {
  return 10 * model.nbodies() + friction_blocks(columns) * model.dof() + (columns.motors ? motor_count(model) : 0);
}

std::vector<std::string> parameter_names(const Model& model, const RegressorColumns& columns) {
  std::vector<std::string> names;
  names.reserve(static_cast<std::size_t>(parameter_count(model, columns)));
  for (const std::string& body : model.body_names)
    for (const char* p : body_parameter) names.push_back(std::string(p) + "_" + body);
  for (const auto& [wanted, prefix] : {std::pair{columns.viscous, "fv_"}, std::pair{columns.coulomb, "fc_"},
                                       std::pair{columns.offset, "fo_"}})
    if (wanted)
      for (const std::string& coordinate : model.coordinate_names) names.push_back(prefix + coordinate);
  if (columns.motors) {
    std::vector<bool> taken(static_cast<std::size_t>(model.dof()), false);
    for (int k = 0; k < motor_count(model); ++k) names.push_back("Im_" + motor_name(model, k, taken));
  }
  return names;
}

VectorXd dynamic_parameters(const Model& model, const RegressorColumns& columns) {
  const int n = model.nbodies(), N = model.dof();
  VectorXd pi(parameter_count(model, columns));
  pi.head(10 * n) = inertial_parameters(model);
  int c = 10 * n;
  // F_V, F_C = (F_C+ + F_C-) / 2 and tau_off = (F_C+ - F_C-) / 2 per coordinate, block by block
  auto block = [&](bool wanted, auto value) {
    if (!wanted) return;
    for (int i = 0; i < N; ++i) pi[c + i] = value(friction_of(model, i));
    c += N;
  };
  block(columns.viscous, [](const JointFriction& f) { return f.viscous; });
  block(columns.coulomb, [](const JointFriction& f) { return 0.5 * (f.coulomb_pos + f.coulomb_neg); });
  block(columns.offset, [](const JointFriction& f) { return 0.5 * (f.coulomb_pos - f.coulomb_neg); });
  if (columns.motors)
    pi.segment(c, motor_count(model)) = model.has_motors() ? model.rotor_inertia : VectorXd::Zero(N);
  return pi;
}

ConstMatrixRef regressor(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                         const ConstVectorRef& qdd, const RegressorColumns& columns) {
  const int n = model.nbodies(), N = model.dof(), P = parameter_count(model, columns);
  if (data.Y_full.cols() < P)
    throw std::invalid_argument("regressor: data was built for a model with fewer motors: build Data(model) again");
  auto Y = data.Y_full.leftCols(P);
  Y.leftCols(10 * n) = regressor(model, data, q, qd, qdd);
  // the friction blocks, diagonal, then the motors
  int c = 10 * n;
  auto diagonal_block = [&](auto entry) {
    Y.middleCols(c, N).setZero();
    for (int i = 0; i < N; ++i) Y(i, c + i) = entry(i);
    c += N;
  };
  if (columns.viscous) diagonal_block([&](int i) { return qd[i]; });
  if (columns.coulomb) diagonal_block([&](int i) { return coulomb_direction(friction_of(model, i), qd[i]); });
  if (columns.offset) diagonal_block([](int) { return 1.0; });
  if (columns.motors)
    for (int k = 0; k < motor_count(model); ++k) motor_column(model, k, qdd, Y.col(c++));
  return Y;
}

namespace {

// dY/dq and dY/dqd of the body columns: rnea_derivatives' recursion on a model whose only inertia
// is one unit parameter (the inverse dynamics is linear in the inertias)
void body_columns_dq_dqd(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& qd,
                         const ConstVectorRef& qdd) {
  const int N = model.dof();
  for (int j = 0; j < model.nbodies(); ++j) {
    for (int k = 0; k < 10; ++k) {
      data.I_unit[j] = in_internal_frame(model, j, from_parameters(Eigen::Matrix<double, 10, 1>::Unit(k)));
      detail::rigid_derivatives(model, data, q, qd.data(), qdd.data(), true, data.I_unit, data.dtau_dq,
                                &data.dtau_dqd);
      data.dY_dq.middleCols((10 * j + k) * N, N) = data.dtau_dq;
      data.dY_dqd.middleCols((10 * j + k) * N, N) = data.dtau_dqd;
    }
    data.I_unit[j] = Inertia{};
  }
}

// dY/dqdd of the body columns: Y(q, 0, e_k) without gravity is column k of each body column's
// inertia matrix (Y is linear in qdd)
void body_columns_dqdd(const Model& model, Data& data, const ConstVectorRef& q) {
  const int N = model.dof(), n = model.nbodies();
  const bool mapped = model.has_coordinate_map();
  const detail::TreeState s = detail::to_tree(model, data, q, nullptr, nullptr);
  data.qd_tree.setZero();
  for (int k = 0; k < N; ++k) {
    // qdd = e_k, in the tree's coordinates T e_k
    if (mapped) {
      data.qdd_tree = model.T.col(k);
    } else {
      data.qdd_tree.setZero();
      data.qdd_tree[k] = 1.0;
    }
    tree_regressor(model, data, {s.q, data.qd_tree.data(), data.qdd_tree.data()}, false,
                   mapped ? data.Y_tree : data.Y);
    if (mapped) data.Y.noalias() = model.T.transpose() * data.Y_tree;
    for (int j = 0; j < 10 * n; ++j) data.dY_dqdd.col(j * N + k) = data.Y.col(j);
  }
}

}  // namespace

RegressorDerivatives regressor_derivatives(const Model& model, Data& data, const ConstVectorRef& q,
                                           const ConstVectorRef& qd, const ConstVectorRef& qdd,
                                           const RegressorColumns& columns) {
  detail::check_configuration(model, q);
  detail::check_size(model, qd, "qd");
  detail::check_size(model, qdd, "qdd");
  const int n = model.nbodies(), N = model.dof(), P = parameter_count(model, columns);
  for (MatrixXd* dY : {&data.dY_dq, &data.dY_dqd, &data.dY_dqdd}) {
    dY->resize(N, P * N);
    dY->setZero();
  }
  body_columns_dq_dqd(model, data, q, qd, qdd);
  body_columns_dqdd(model, data, q);
  // friction: d(qd_i)/dqd_i = 1, ds(qd_i)/dqd_i; the offset is constant
  int c = 10 * n;
  if (columns.viscous) {
    for (int i = 0; i < N; ++i) data.dY_dqd(i, (c + i) * N + i) = 1.0;
    c += N;
  }
  if (columns.coulomb) {
    for (int i = 0; i < N; ++i)
      data.dY_dqd(i, (c + i) * N + i) = coulomb_direction_derivative(friction_of(model, i), qd[i]);
    c += N;
  }
  if (columns.offset) c += N;
  // motor k: d(Gamma_k^T Gamma_k qdd)/dqdd = Gamma_k^T Gamma_k
  if (columns.motors) {
    for (int k = 0; k < motor_count(model); ++k, ++c) {
      if (model.has_motors())
        data.dY_dqdd.middleCols(c * N, N).noalias() = model.Gamma.row(k).transpose() * model.Gamma.row(k);
      else
        data.dY_dqdd(k, c * N + k) = 1.0;
    }
  }
  return {data.dY_dq, data.dY_dqd, data.dY_dqdd};
}

std::vector<std::string> set_inertial_parameters(Model& model, const ConstVectorRef& pi, InertiaCheck check) {
  const int n = model.nbodies();
  if (pi.size() != 10 * n)
    throw std::invalid_argument("inertial parameters: expected 10 per body (" + std::to_string(10 * n) + "), got " +
                                std::to_string(pi.size()));
  std::vector<Inertia> I(static_cast<std::size_t>(n));
  std::vector<std::string> unphysical;
  for (int i = 0; i < n; ++i) {
    const BodyInertia b = about_com(model, i, pi.segment<10>(10 * i));
    try {
      validate_inertia(model.body_names[static_cast<std::size_t>(i)], b);
    } catch (const ModelError& e) {
      if (check == InertiaCheck::Physical) throw;
      unphysical.push_back(e.what());
    }
    I[static_cast<std::size_t>(i)] = in_internal_frame(model, i, from_parameters(pi.segment<10>(10 * i)));
  }
  model.I = std::move(I);
  return unphysical;
}

std::vector<std::string> set_dynamic_parameters(Model& model, const ConstVectorRef& pi,
                                                const RegressorColumns& columns, InertiaCheck check) {
  const int n = model.nbodies(), N = model.dof(), P = parameter_count(model, columns);
  if (pi.size() != P)
    throw std::invalid_argument("dynamic parameters: expected " + std::to_string(P) + ", got " +
                                std::to_string(pi.size()));
  Model out = model;  // changed only when every part is valid
  std::vector<std::string> unphysical = set_inertial_parameters(out, pi.head(10 * n), check);
  int c = 10 * n;
  const int viscous = columns.viscous ? c : -1;
  c += columns.viscous ? N : 0;
  const int coulomb = columns.coulomb ? c : -1;
  c += columns.coulomb ? N : 0;
  const int offset = columns.offset ? c : -1;
  c += columns.offset ? N : 0;
  if (friction_blocks(columns) > 0) {
    for (int i = 0; i < N; ++i) {
      JointFriction f = friction_of(model, i);
      if (viscous >= 0) f.viscous = pi[viscous + i];
      if (coulomb >= 0 || offset >= 0) {
        // F_C+- = F_C +- tau_off, each from pi or from the model
        const double F_C = coulomb >= 0 ? pi[coulomb + i] : 0.5 * (f.coulomb_pos + f.coulomb_neg);
        const double tau_off = offset >= 0 ? pi[offset + i] : 0.5 * (f.coulomb_pos - f.coulomb_neg);
        f.coulomb_pos = F_C + tau_off;
        f.coulomb_neg = F_C - tau_off;
      }
      out.set_friction(i, f);
    }
  }
  // without motors, zero rotor inertias (dynamic_parameters' values) leave none
  if (columns.motors && (model.has_motors() || !pi.segment(c, motor_count(model)).isZero(0.0))) {
    const MatrixXd Gamma = model.has_motors() ? model.Gamma : MatrixXd(MatrixXd::Identity(N, N));
    out.set_motors(pi.segment(c, motor_count(model)), Gamma);
  }
  model = std::move(out);
  return unphysical;
}

}  // namespace robodyn
