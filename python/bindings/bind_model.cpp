// robodyn::Model (building and description) and its workspace robodyn::Data.
#include <pybind11/native_enum.h>
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"

namespace robodyn::python {

using namespace pybind11::literals;

namespace {

void bind_parameters(py::module_& m) {
  py::native_enum<JointType>(m, "JointType", "enum.Enum", "Joint type: Revolute or Prismatic.")
      .value("Revolute", JointType::Revolute)
      .value("Prismatic", JointType::Prismatic)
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
}

void bind_model_class(py::module_& m) {
  py::class_<Model>(m, "Model",
                    "Kinematic tree of bodies, each moved by one revolute or prismatic joint.\n"
                    "Placements are 4x4 homogeneous transforms; frames are named.")
      .def(py::init<const std::string&>(), "base"_a = "base", "An empty tree whose fixed base frame is `base`.")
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
      .def_property_readonly("dof", &Model::dof, "Number of independent coordinates N.")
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
      .def("frame_id", &Model::frame_id, "name"_a, "Index of frame `name` (ValueError if unknown).")
      .def_property(
          "end_effector", [](const Model& model) { return model.end_effector; },
          [](Model& model, int frame) {
            if (frame < 0 || frame >= static_cast<int>(model.frames.size()))
              throw std::invalid_argument("end_effector: frame index " + std::to_string(frame) + " out of range");
            model.end_effector = frame;
          },
          "Index of the default frame of jacobian().");
}

}  // namespace

void bind_model(py::module_& m) {
  bind_parameters(m);
  bind_model_class(m);
  py::class_<Data>(m, "Data", "Workspace of one thread for a model: every buffer, allocated once.")
      .def(py::init<const Model&>(), "model"_a);
}

}  // namespace robodyn::python
