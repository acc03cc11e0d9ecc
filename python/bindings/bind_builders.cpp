// Models from URDF (robodyn::urdf) and from Denavit-Hartenberg tables (robodyn::dh).
#include <pybind11/native_enum.h>
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"

namespace robodyn::python {

using namespace pybind11::literals;

namespace {

urdf::Options urdf_options(const std::string& root, const std::string& tip,
                           const std::vector<std::string>& locked_joints, const Array& gravity, bool friction,
                           bool strict, bool mimic, bool floating_base) {
  urdf::Options options{root, tip, locked_joints, fixed_arg<3, 1>(gravity, "gravity"), friction};
  options.strict = strict;
  options.mimic = mimic;
  options.floating_base = floating_base;
  return options;
}

// The model and its warnings as (kind, message, name, links, on_base, size) tuples, kind "inertia" or "mimic".
template <typename Load>
py::tuple with_warnings(Load&& load) {
  std::vector<urdf::LoadWarning> warnings;
  Model model = load(&warnings);
  py::list out;
  for (const urdf::LoadWarning& w : warnings)
    out.append(py::make_tuple(w.kind == urdf::LoadWarning::Kind::Inertia ? "inertia" : "mimic", w.message, w.name,
                              w.links, w.on_base, w.size));
  return py::make_tuple(std::move(model), out);
}

}  // namespace

void bind_builders(py::module_& m) {
  m.def(
      "urdf_load",
      [](const std::string& path, const std::string& root, const std::string& tip,
         const std::vector<std::string>& locked_joints, const Array& gravity, bool friction, bool strict, bool mimic,
         bool floating_base) {
        const urdf::Options options =
            urdf_options(root, tip, locked_joints, gravity, friction, strict, mimic, floating_base);
        return with_warnings([&](auto* warnings) { return urdf::load(path, options, warnings); });
      },
      "path"_a, "root"_a, "tip"_a, "locked_joints"_a, "gravity"_a, "friction"_a, "strict"_a, "mimic"_a,
      "floating_base"_a,
      "A model from a URDF file and its warnings: (model, [(kind, message, name, links, on_base, size), ...]). "
      "`root`/`tip` (empty: the whole tree) extract a chain, `locked_joints` are welded at position 0, `friction` "
      "reads <dynamics damping friction>, `strict` refuses unphysical inertias, `mimic` maps <mimic> joints onto "
      "their masters, `floating_base` moves the root link by the free-flyer 'root_joint' in the frame 'universe'.");
  m.def(
      "urdf_load_string",
      [](const std::string& xml, const std::string& root, const std::string& tip,
         const std::vector<std::string>& locked_joints, const Array& gravity, bool friction, bool strict, bool mimic,
         bool floating_base) {
        const urdf::Options options =
            urdf_options(root, tip, locked_joints, gravity, friction, strict, mimic, floating_base);
        return with_warnings([&](auto* warnings) { return urdf::load_string(xml, options, warnings); });
      },
      "xml"_a, "root"_a, "tip"_a, "locked_joints"_a, "gravity"_a, "friction"_a, "strict"_a, "mimic"_a,
      "floating_base"_a,
      "The same as urdf_load from URDF XML text.");

  m.def("tree_model", &tree_model, "model"_a,
        "The kinematic tree alone, one coordinate per joint (q_tree): bodies, frames, gravity and end effector, "
        "without coordinate map, motors or friction.");

  py::native_enum<dh::Convention>(m, "DHConvention", "enum.Enum",
                                  "Standard (frame i at the far end of link i) or Modified (Craig).")
      .value("Standard", dh::Convention::Standard)
      .value("Modified", dh::Convention::Modified)
      .finalize();

  py::class_<dh::Row>(m, "DHRow", "One DH row: a, alpha, d, theta (offset), joint type, inertia, limits.")
      .def(py::init([](double a, double alpha, double d, double theta, JointType type, const BodyInertia& inertia,
                       const JointLimits& limits) { return dh::Row{a, alpha, d, theta, type, inertia, limits}; }),
           "a"_a, "alpha"_a, "d"_a, "theta"_a, "type"_a, "inertia"_a, "limits"_a);

  m.def(
      "dh_build",
      [](const std::vector<dh::Row>& rows, dh::Convention convention, const Array& gravity) {
        return dh::build(rows, convention, fixed_arg<3, 1>(gravity, "gravity"));
      },
      "rows"_a, "convention"_a, "gravity"_a,
      "A serial chain from DH rows: bodies link1..linkN, joints joint1..jointN.");
}

}  // namespace robodyn::python
