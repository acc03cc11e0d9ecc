// Pickling of Model and ElasticJoints: the state is a dict of numbers, strings and float64
// arrays holding every field, so a model sent to another process (multiprocessing, Dask) is the
// same model bit for bit. A state is checked before it becomes a Model: a corrupt or foreign
// one raises ValueError instead of building a model that algorithms would index out of bounds.
#include <pybind11/stl.h>

#include "bindings.hpp"

namespace robodyn::python {

namespace {

constexpr int format_version = 1;  // of the Model state; raise it when the fields change

// The state lists the fields one by one: these fail when a struct gains or loses one (x86-64, libstdc++).
#if defined(__x86_64__) && defined(__GLIBCXX__)
// (crba_body is derived, not in the state: model_from_state rebuilds it)
static_assert(sizeof(Model) == 504, "robodyn::Model changed: update model_state and model_from_state");
static_assert(sizeof(Frame) == 136 && sizeof(JointFriction) == 80 && sizeof(JointLimits) == 32,
              "robodyn::Frame, JointFriction or JointLimits changed: update model_state and model_from_state");
static_assert(sizeof(Transform) == 96 && sizeof(Inertia) == 104 && sizeof(Placement) == 96,
              "robodyn::Transform, Inertia or Placement changed: update model_state and model_from_state");
#endif

using RowMatrix3d = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// ---- writing: per-entry 3-vectors, 3x3 matrices and limits as (n, 3), (n, 3, 3), (n, 4) arrays ----

template <typename Get>
py::array_t<double> vectors(std::size_t n, Get get) {
  py::array_t<double> out = new_array({static_cast<Index>(n), 3});
  for (std::size_t i = 0; i < n; ++i) Eigen::Map<Vector3d>(out.mutable_data() + 3 * i) = get(i);
  return out;
}

template <typename Get>
py::array_t<double> matrices(std::size_t n, Get get) {
  py::array_t<double> out = new_array({static_cast<Index>(n), 3, 3});
  for (std::size_t i = 0; i < n; ++i) Eigen::Map<RowMatrix3d>(out.mutable_data() + 9 * i) = get(i);
  return out;
}

py::array_t<double> limit_rows(const std::vector<JointLimits>& limits) {
  py::array_t<double> out = new_array({static_cast<Index>(limits.size()), 4});
  double* row = out.mutable_data();
  for (const JointLimits& l : limits) {
    for (double value : {l.lower, l.upper, l.velocity, l.effort}) *row++ = value;
  }
  return out;
}

py::array_t<double> friction_rows(const std::vector<JointFriction>& friction) {
  py::array_t<double> out = new_array({static_cast<Index>(friction.size()), 10});
  double* row = out.mutable_data();
  for (const JointFriction& f : friction) {
    for (double value : {static_cast<double>(f.kind), f.viscous, f.coulomb_pos, f.coulomb_neg, f.breakaway,
                         f.stribeck_velocity, f.stribeck_exponent, f.smoothing, f.sigma0, f.sigma1})
      *row++ = value;
  }
  return out;
}

py::dict model_state(const Model& model) {
  const std::size_t n = model.parent.size(), frames = model.frames.size();
  py::dict s;
  s["format"] = format_version;
  s["name"] = model.name;
  s["gravity"] = to_array(model.gravity, true);
  s["end_effector"] = model.end_effector;
  // the tree, one entry per body
  std::vector<int> prismatic;
  for (JointType type : model.joint_type) prismatic.push_back(type == JointType::Prismatic);
  s["parent"] = model.parent;
  s["prismatic"] = prismatic;
  s["X_tree_E"] = matrices(n, [&](std::size_t i) { return model.X_tree[i].E; });
  s["X_tree_r"] = vectors(n, [&](std::size_t i) { return model.X_tree[i].r; });
  std::vector<double> mass;
  for (const Inertia& I : model.I) mass.push_back(I.m);
  s["mass"] = mass;
  s["h"] = vectors(n, [&](std::size_t i) { return model.I[i].h; });
  s["I"] = matrices(n, [&](std::size_t i) { return model.I[i].I; });
  s["user_frame_R"] = matrices(n, [&](std::size_t i) { return model.user_frame[i].R; });
  s["user_frame_p"] = vectors(n, [&](std::size_t i) { return model.user_frame[i].p; });
  s["body_names"] = model.body_names;
  s["joint_names"] = model.joint_names;
  s["joint_axis"] = vectors(n, [&](std::size_t i) { return model.joint_axis[i]; });
  s["limits"] = limit_rows(model.limits);
  // the frames
  std::vector<std::string> frame_names;
  std::vector<int> frame_bodies;
  for (const Frame& f : model.frames) {
    frame_names.push_back(f.name);
    frame_bodies.push_back(f.body);
  }
  s["frame_names"] = frame_names;
  s["frame_bodies"] = frame_bodies;
  s["frame_R"] = matrices(frames, [&](std::size_t i) { return model.frames[i].placement.R; });
  s["frame_p"] = vectors(frames, [&](std::size_t i) { return model.frames[i].placement.p; });
  // the coordinates q, motors and friction
  s["T"] = to_array(model.T);
  s["q0"] = to_array(model.q0, true);
  s["coordinate_names"] = model.coordinate_names;
  s["coordinate_limits"] = limit_rows(model.coordinate_limits);
  s["rotor_inertia"] = to_array(model.rotor_inertia, true);
  s["Gamma"] = to_array(model.Gamma);
  s["B_m"] = to_array(model.B_m);
  s["friction"] = friction_rows(model.friction);
  return s;
}

// ---- reading: every entry checked for its type and shape ----

[[noreturn]] void bad_state(const std::string& what) { throw std::invalid_argument("Model state: " + what); }

py::object entry(const py::dict& s, const char* key) {
  if (!s.contains(key)) bad_state(std::string("no '") + key + "' entry (not a robodyn Model state)");
  return s[key];
}

template <typename T>
T value(const py::dict& s, const char* key) {
  try {
    return entry(s, key).cast<T>();
  } catch (const py::cast_error&) {
    bad_state(std::string("'") + key + "' has the wrong type");
  }
}

// A float64 array of the given shape (finite unless `finite` is false: limits may be infinite)
Array array(const py::dict& s, const char* key, std::initializer_list<Index> shape, bool finite = true) {
  const Array a = value<Array>(s, key);
  if (finite)
    check_array(a, key, shape);
  else
    check_shape(a, key, shape);
  return a;
}

Matrix3d matrix_at(const Array& a, Index i) { return Eigen::Map<const RowMatrix3d>(a.data() + 9 * i); }
Vector3d vector_at(const Array& a, Index i) { return Eigen::Map<const Vector3d>(a.data() + 3 * i); }
MatrixXd matrix(const Array& a) { return Samples(a.data(), a.shape(0), a.shape(1)); }

std::vector<JointLimits> limits(const py::dict& s, const char* key, Index n) {
  const Array a = array(s, key, {n, 4}, false);
  std::vector<JointLimits> out(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) out[i] = {a.data()[4 * i], a.data()[4 * i + 1], a.data()[4 * i + 2], a.data()[4 * i + 3]};
  return out;
}

std::vector<JointFriction> friction(const py::dict& s, Index N) {
  const Array a = value<Array>(s, "friction");
  const Index k = a.ndim() == 2 ? a.shape(0) : -1;
  check_array(a, "friction", {k == 0 ? 0 : N, 10});
  std::vector<JointFriction> out(static_cast<std::size_t>(k));
  for (Index i = 0; i < k; ++i) {
    const double* r = a.data() + 10 * i;
    if (r[0] != 0.0 && r[0] != 1.0) bad_state("friction kind of coordinate " + std::to_string(i) + " is not 0 or 1");
    out[i] = {static_cast<JointFriction::Kind>(static_cast<int>(r[0])), r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8],
              r[9]};
  }
  return out;
}

// The tree: parent[i] < i, and every per-body entry n long
void read_tree(const py::dict& s, Model& model) {
  model.parent = value<std::vector<int>>(s, "parent");
  const Index n = static_cast<Index>(model.parent.size());
  for (Index i = 0; i < n; ++i)
    if (model.parent[i] < -1 || model.parent[i] >= i) bad_state("parent of body " + std::to_string(i) + " is not below it");
  const auto prismatic = value<std::vector<int>>(s, "prismatic");
  const auto mass = value<std::vector<double>>(s, "mass");
  model.body_names = value<std::vector<std::string>>(s, "body_names");
  model.joint_names = value<std::vector<std::string>>(s, "joint_names");
  if (static_cast<Index>(prismatic.size()) != n || static_cast<Index>(mass.size()) != n ||
      static_cast<Index>(model.body_names.size()) != n || static_cast<Index>(model.joint_names.size()) != n)
    bad_state("the per-body entries do not all have " + std::to_string(n) + " entries");
  const Array E = array(s, "X_tree_E", {n, 3, 3}), r = array(s, "X_tree_r", {n, 3});
  const Array h = array(s, "h", {n, 3}), I = array(s, "I", {n, 3, 3});
  const Array R = array(s, "user_frame_R", {n, 3, 3}), p = array(s, "user_frame_p", {n, 3});
  const Array axis = array(s, "joint_axis", {n, 3});
  model.limits = limits(s, "limits", n);
  model.joint_type.clear();
  model.X_tree.clear();
  model.I.clear();
  model.user_frame.clear();
  model.joint_axis.clear();
  for (Index i = 0; i < n; ++i) {
    model.joint_type.push_back(prismatic[i] ? JointType::Prismatic : JointType::Revolute);
    model.X_tree.push_back(Transform{matrix_at(E, i), vector_at(r, i)});
    model.I.push_back(Inertia{mass[i], vector_at(h, i), matrix_at(I, i)});
    model.user_frame.push_back(Placement{matrix_at(R, i), vector_at(p, i)});
    model.joint_axis.push_back(vector_at(axis, i));
  }
  model.update_crba_bodies();
}

// The frames: frames[0] the base, each on a body of the tree
void read_frames(const py::dict& s, Model& model) {
  const auto names = value<std::vector<std::string>>(s, "frame_names");
  const auto bodies = value<std::vector<int>>(s, "frame_bodies");
  const Index f = static_cast<Index>(names.size());
  if (f == 0 || static_cast<Index>(bodies.size()) != f) bad_state("the frame entries do not match");
  const Array R = array(s, "frame_R", {f, 3, 3}), p = array(s, "frame_p", {f, 3});
  model.frames.clear();
  for (Index i = 0; i < f; ++i) {
    if (bodies[i] < -1 || bodies[i] >= model.nbodies()) bad_state("frame '" + names[i] + "' is on no body");
    model.frames.push_back(Frame{names[i], bodies[i], Placement{matrix_at(R, i), vector_at(p, i)}});
  }
  model.end_effector = value<int>(s, "end_effector");
  if (model.end_effector < 0 || model.end_effector >= f) bad_state("end_effector is not a frame");
}

// The coordinate map, the N coordinates' names and limits, motors and friction
void read_coordinates(const py::dict& s, Model& model) {
  const Index n = model.nbodies();
  const Array T = value<Array>(s, "T");
  const bool map = T.ndim() == 2 && T.size() > 0;
  check_array(T, "T", {map ? n : 0, map ? T.shape(1) : 0});
  model.T = matrix(T);
  model.q0 = Vector(array(s, "q0", {map ? n : 0}).data(), map ? n : 0);
  const Index N = model.dof();
  model.coordinate_names = value<std::vector<std::string>>(s, "coordinate_names");
  if (static_cast<Index>(model.coordinate_names.size()) != N) bad_state("coordinate_names has not N entries");
  model.coordinate_limits = limits(s, "coordinate_limits", N);
  const Array rotor_inertia = value<Array>(s, "rotor_inertia");
  const Index motors = rotor_inertia.ndim() == 1 ? rotor_inertia.shape(0) : -1;
  check_array(rotor_inertia, "rotor_inertia", {motors});
  model.rotor_inertia = Vector(rotor_inertia.data(), motors);
  model.Gamma = matrix(array(s, "Gamma", {motors, motors ? N : 0}));
  model.B_m = matrix(array(s, "B_m", {motors ? N : 0, motors ? N : 0}));
  model.friction = friction(s, N);
}

Model model_from_state(const py::dict& s) {
  if (value<int>(s, "format") != format_version)
    bad_state("format " + std::to_string(value<int>(s, "format")) + ", this robodyn reads format " +
              std::to_string(format_version));
  Model model;
  model.name = value<std::string>(s, "name");
  model.gravity = Vector3d(Vector(array(s, "gravity", {3}).data(), 3));
  read_tree(s, model);
  read_frames(s, model);
  read_coordinates(s, model);
  return model;
}

}  // namespace

void bind_serialization(py::module_& m) {
  auto model_class = py::reinterpret_borrow<py::class_<Model>>(m.attr("Model"));
  model_class.def(py::pickle([](const Model& model) { return model_state(model); },
                             [](const py::dict& state) { return model_from_state(state); }));
  auto elastic_class = py::reinterpret_borrow<py::class_<ElasticJoints>>(m.attr("ElasticJoints"));
  elastic_class.def(py::pickle(
      [](const ElasticJoints& e) { return py::make_tuple(to_array(e.K, true), to_array(e.D, true)); },
      [](const py::tuple& state) {
        if (state.size() != 2) throw std::invalid_argument("ElasticJoints state: expected (K, D)");
        const Array K = state[0].cast<Array>(), D = state[1].cast<Array>();
        check_array(K, "K", {-1});
        return ElasticJoints(Vector(K.data(), K.shape(0)), vector_arg(D, "D", K.shape(0)));
      }));
}

}  // namespace robodyn::python
