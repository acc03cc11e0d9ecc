// robodyn::Model (building and description) and its workspace robodyn::Data.
#include <pybind11/native_enum.h>
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"

namespace robodyn::python {

using namespace pybind11::literals;

namespace {

void bind_parameters(py::module_& m) {
  py::native_enum<JointType>(m, "JointType", "enum.Enum",
                             "Joint type: Revolute, Prismatic, or the multi-dof FreeFlyer, Spherical and Planar.")
      .value("Revolute", JointType::Revolute)
      .value("Prismatic", JointType::Prismatic)
      .value("FreeFlyer", JointType::FreeFlyer)
      .value("Spherical", JointType::Spherical)
      .value("Planar", JointType::Planar)
      .finalize();
  py::native_enum<JointConfiguration>(m, "JointConfiguration", "enum.Enum",
                                      "How a body's placement follows q: its own coordinate (Scalar), a multi-dof "
                                      "joint's configuration (FreeFlyer, Spherical, Planar: its first sub-body), or "
                                      "fixed to that (Rigid: the later sub-bodies).")
      .value("Scalar", JointConfiguration::Scalar)
      .value("FreeFlyer", JointConfiguration::FreeFlyer)
      .value("Spherical", JointConfiguration::Spherical)
      .value("Planar", JointConfiguration::Planar)
      .value("Rigid", JointConfiguration::Rigid)
      .finalize();
  py::native_enum<Reference>(m, "Reference", "enum.Enum",
                             "Where a frame's twist or wrench is taken: LocalWorldAligned (the frame's origin, base "
                             "axes), Local (the frame's origin and axes), World (the base origin, base axes).")
      .value("LocalWorldAligned", Reference::LocalWorldAligned)
      .value("Local", Reference::Local)
      .value("World", Reference::World)
      .finalize();

  py::class_<JointLimits>(m, "JointLimits", "Position, velocity and effort limits of one joint (inf: unknown).")
      .def(py::init([](double lower, double upper, double velocity, double effort) {
             return JointLimits{lower, upper, velocity, effort};
           }),
           "lower"_a, "upper"_a, "velocity"_a, "effort"_a)
      .def_readonly("lower", &JointLimits::lower)
      .def_readonly("upper", &JointLimits::upper)
      .def_readonly("velocity", &JointLimits::velocity)
      .def_readonly("effort", &JointLimits::effort);

  py::class_<BodyInertia>(m, "BodyInertia",
                          "Inertial parameters in the body frame: mass, centre of mass com (3,), "
                          "inertia (3, 3) about the centre of mass.")
      .def(py::init([](double mass, const Array& com, const Array& inertia) {
             return BodyInertia{mass, fixed_arg<3, 1>(com, "com"), fixed_arg<3, 3>(inertia, "inertia")};
           }),
           "mass"_a, "com"_a, "inertia"_a)
      .def_readonly("mass", &BodyInertia::mass)
      .def_property_readonly("com", [](const BodyInertia& b) { return to_array(b.com, true); })
      .def_property_readonly("inertia", [](const BodyInertia& b) { return to_array(b.inertia); });

  py::native_enum<JointFriction::Kind>(m, "FrictionKind", "enum.Enum",
                                       "Friction model of a joint: Static (no internal state) or LuGre.")
      .value("Static", JointFriction::Kind::Static)
      .value("LuGre", JointFriction::Kind::LuGre)
      .finalize();

  py::class_<JointFriction>(m, "JointFriction",
                            "Friction of one joint (docs/math.md section 2); the levels are magnitudes >= 0.\n"
                            "Static: F_V v + (F_C + (F_S - F_C) exp(-|v / v_s|^delta)) s(v), F_C = coulomb_pos for\n"
                            "v > 0 and coulomb_neg for v < 0, s = sgn or tanh(v / smoothing); no Stribeck term while\n"
                            "breakaway is 0. LuGre: dz/dt = v - sigma0 |v| z / g(v), tau_f = sigma0 z + sigma1 dz/dt +\n"
                            "viscous v, g(v) = F_C + (F_S - F_C) exp(-(v / v_s)^2).")
      .def(py::init([](JointFriction::Kind kind, double viscous, double coulomb_pos, double coulomb_neg,
                       double breakaway, double stribeck_velocity, double stribeck_exponent, double smoothing,
                       double sigma0, double sigma1) {
             return JointFriction{kind,     viscous,           coulomb_pos,       coulomb_neg, breakaway,
                                  stribeck_velocity, stribeck_exponent, smoothing, sigma0,     sigma1};
           }),
           py::arg_v("kind", JointFriction::Kind::Static, "FrictionKind.Static"), "viscous"_a = 0.0, "coulomb_pos"_a = 0.0, "coulomb_neg"_a = 0.0,
           "breakaway"_a = 0.0, "stribeck_velocity"_a = 0.0, "stribeck_exponent"_a = 2.0, "smoothing"_a = 0.0,
           "sigma0"_a = 0.0, "sigma1"_a = 0.0)
      .def_readonly("kind", &JointFriction::kind)
      .def_readonly("viscous", &JointFriction::viscous)
      .def_readonly("coulomb_pos", &JointFriction::coulomb_pos)
      .def_readonly("coulomb_neg", &JointFriction::coulomb_neg)
      .def_readonly("breakaway", &JointFriction::breakaway)
      .def_readonly("stribeck_velocity", &JointFriction::stribeck_velocity)
      .def_readonly("stribeck_exponent", &JointFriction::stribeck_exponent)
      .def_readonly("smoothing", &JointFriction::smoothing)
      .def_readonly("sigma0", &JointFriction::sigma0)
      .def_readonly("sigma1", &JointFriction::sigma1);
}

// Motors, friction and the coordinate map: each setter validates everything before it changes the model.
template <typename Class>
void bind_coordinates(Class& model_class) {
  model_class
      .def(
          "set_coordinate_map",
          [](Model& model, const Array& T, const Array& q0, const std::vector<std::string>& names,
             const std::vector<JointLimits>& limits) {
            check_array(T, "T", {model.tree_dof(), -1});
            const Samples T_rows(T.data(), T.shape(0), T.shape(1));
            model.set_coordinate_map(T_rows, vector_arg(q0, "q0", model.tree_dof()), names, limits);
          },
          "T"_a, "q0"_a, "names"_a, "limits"_a,
          "q_tree = T q + q0: T (tree_dof, N) of full column rank; `names` and `limits` describe the N "
          "coordinates. Clears motors and friction.")
      .def_property_readonly(
          "coordinate_map", [](const Model& model) { return to_array(model.T); },
          "T (tree_dof, N) of q_tree = T q + q0 (empty without a map).")
      .def_property_readonly(
          "coordinate_offset", [](const Model& model) { return to_array(model.q0, true); },
          "q0 (tree_dof,) of q_tree = T q + q0 (empty without a map).")
      .def_property_readonly("has_coordinate_map", &Model::has_coordinate_map)
      .def_readonly("coordinate_names", &Model::coordinate_names, "Names of the N coordinates q.")
      .def_readonly("coordinate_limits", &Model::coordinate_limits, "Limits of the N coordinates q.")
      .def_property_readonly("tree_dof", &Model::tree_dof, "Number of tree joints.")
      .def(
          "set_motors",
          [](Model& model, const Array& rotor_inertia, const Array& Gamma) {
            check_array(rotor_inertia, "rotor_inertia", {-1});
            check_array(Gamma, "Gamma", {rotor_inertia.shape(0), model.dof()});
            const Samples G(Gamma.data(), Gamma.shape(0), Gamma.shape(1));
            model.set_motors(vector_arg(rotor_inertia, "rotor_inertia", rotor_inertia.shape(0)), G);
          },
          "rotor_inertia"_a, "Gamma"_a,
          "Motors with rotor inertias I_m (> 0) behind the transmission theta_m = Gamma q (motors x N, full "
          "row rank): B_m = Gamma^T diag(I_m) Gamma.")
      .def_property_readonly("has_motors", &Model::has_motors)
      .def_property_readonly(
          "rotor_inertia", [](const Model& model) { return to_array(model.rotor_inertia, true); },
          "I_m per motor (empty without motors).")
      .def_property_readonly(
          "Gamma", [](const Model& model) { return to_array(model.Gamma); },
          "The transmission theta_m = Gamma q (empty without motors).")
      .def_property_readonly(
          "B_m", [](const Model& model) { return to_array(model.B_m); },
          "The reflected rotor inertia Gamma^T diag(I_m) Gamma (empty without motors).")
      .def(
          "set_friction",
          [](Model& model, const std::vector<JointFriction>& friction) {
            if (static_cast<int>(friction.size()) != model.dof())
              throw std::invalid_argument("friction: give one JointFriction per coordinate (" +
                                          std::to_string(model.dof()) + "), got " + std::to_string(friction.size()));
            Model checked = model;  // every joint validated before the model changes
            for (int i = 0; i < model.dof(); ++i) checked.set_friction(i, friction[i]);
            model.friction = checked.friction;
          },
          "friction"_a, "Friction of every coordinate, one JointFriction each (ValueError naming the joint).")
      .def_property_readonly("has_friction", &Model::has_friction)
      .def_readonly("friction", &Model::friction, "Friction per coordinate (empty without friction).")
      .def_property_readonly("is_tree", &Model::is_tree,
                             "True when ABA applies: no coordinate map and a diagonal B_m.");
}

void bind_model_class(py::module_& m) {
  py::class_<Model> model_class(m, "Model",
                                "Kinematic tree of bodies, each moved by one revolute or prismatic joint.\n"
                                "Placements are 4x4 homogeneous transforms; frames are named; the N "
                                "coordinates q map to the tree joints (coordinate map), motors and friction act "
                                "on q.");
  model_class.def(py::init<const std::string&>(), "base"_a = "base", "An empty tree whose fixed base frame is `base`.")
      .def(
          "add_body",
          [](Model& model, const std::string& name, const std::string& parent, const std::string& joint_name,
             JointType type, const Array& axis, const Array& origin, const BodyInertia& inertia,
             const JointLimits& limits, const Array& body_origin) {
            return model.add_body(name, parent, joint_name, type, fixed_arg<3, 1>(axis, "axis"),
                                  placement_arg(origin, "origin"), inertia, limits,
                                  placement_arg(body_origin, "body_origin"));
          },
          "name"_a, "parent"_a, "joint_name"_a, "type"_a, "axis"_a, "origin"_a, "inertia"_a, "limits"_a,
          "body_origin"_a,
          "Adds a body moved by joint `joint_name` about `axis` (joint frame); `origin` places the joint "
          "frame in frame `parent`, `body_origin` the body frame in the moving joint frame. Returns the "
          "body index.")
      .def(
          "add_fixed_body",
          [](Model& model, const std::string& name, const std::string& parent, const Array& origin,
             const BodyInertia& inertia) {
            return model.add_fixed_body(name, parent, placement_arg(origin, "origin"), inertia);
          },
          "name"_a, "parent"_a, "origin"_a, "inertia"_a,
          "Adds a link welded to frame `parent` (merged into the body carrying it). Returns the frame index.")
      .def(
          "add_frame",
          [](Model& model, const std::string& name, const std::string& parent, const Array& origin) {
            return model.add_frame(name, parent, placement_arg(origin, "origin"));
          },
          "name"_a, "parent"_a, "origin"_a, "Adds a massless named frame. Returns the frame index.")
      .def_property(
          "gravity", [](const Model& model) { return to_array(model.gravity, true); },
          [](Model& model, const Array& g) { model.set_gravity(fixed_arg<3, 1>(g, "gravity")); },
          "Gravity (3,) in the base frame.")
      .def_property_readonly("dof", &Model::dof, "Number of independent coordinates N (= nv).")
      .def_property_readonly("nv", &Model::nv, "The size of the velocity, nv = dof.")
      .def_property_readonly("nq", &Model::nq, "The size of the configuration q.")
      .def_readonly("configurations", &Model::configuration, "How each body's placement follows q.")
      .def_readonly("multi_dof_first", &Model::multi_dof_first, "The first body of each multi-dof joint.")
      .def_readonly("multi_dof_names", &Model::multi_dof_names, "The name of each multi-dof joint.")
      .def_readwrite("name", &Model::name, "The robot's name (URDF <robot name>), may be empty.")
      .def_readonly("body_names", &Model::body_names)
      .def_readonly("joint_names", &Model::joint_names)
      .def_readonly("joint_types", &Model::joint_type)
      .def_readonly("limits", &Model::limits)
      .def_property_readonly(
          "masses",
          [](const Model& model) {
            py::array_t<double> out = new_array({model.nbodies()});
            for (int i = 0; i < model.nbodies(); ++i) out.mutable_at(i) = model.I[i].m;
            return out;
          },
          "Body masses (nbodies,), merged fixed links included.")
      .def("total_mass", &Model::total_mass)
      .def_property_readonly(
          "frame_names",
          [](const Model& model) {
            std::vector<std::string> names;
            for (const Frame& f : model.frames) names.push_back(f.name);
            return names;
          },
          "Every frame: the base, then bodies, fixed links and added frames, in order of creation.")
      .def_property_readonly(
          "frame_bodies",
          [](const Model& model) {
            std::vector<int> bodies;
            for (const Frame& f : model.frames) bodies.push_back(f.body);
            return bodies;
          },
          "The body each frame is welded to, in frame order (-1: the base).")
      .def_readonly("parents", &Model::parent, "The parent body of each body (-1: the base); parents[i] < i.")
      .def("frame_id", &Model::frame_id, "name"_a, "Index of frame `name` (ValueError if unknown).")
      .def_property(
          "end_effector", [](const Model& model) { return model.end_effector; },
          [](Model& model, int frame) {
            if (frame < 0 || frame >= static_cast<int>(model.frames.size()))
              throw std::invalid_argument("end_effector: frame index " + std::to_string(frame) + " out of range");
            model.end_effector = frame;
          },
          "Index of the default frame of jacobian().");
  bind_coordinates(model_class);
}

}  // namespace

void bind_model(py::module_& m) {
  bind_parameters(m);
  bind_model_class(m);
  py::class_<Data>(m, "Data", "Workspace of one thread for a model: every buffer, allocated once.")
      .def(py::init<const Model&>(), "model"_a);
}

}  // namespace robodyn::python
