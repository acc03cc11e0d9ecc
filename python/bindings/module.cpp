// robodyn._core: the C++ core seen from Python. Thin: arrays in, arrays out.
#include "bindings.hpp"

#define ROBODYN_STRINGIFY(x) #x
#define ROBODYN_TO_STRING(x) ROBODYN_STRINGIFY(x)

PYBIND11_MODULE(_core, m) {
  m.doc() =
      "robodyn C++ core: Model, Data and the dynamics algorithms.\n\n"
      "Functions taking a Data evaluate one sample in that workspace; the *_batch functions\n"
      "evaluate a (T, N) batch row by row in one C++ loop with the GIL released.";
  m.attr("__version__") = ROBODYN_TO_STRING(ROBODYN_VERSION);
  robodyn::python::bind_model(m);
  robodyn::python::bind_builders(m);
  robodyn::python::bind_export(m);
  robodyn::python::bind_dynamics(m);
  robodyn::python::bind_friction(m);
  robodyn::python::bind_kinematics(m);
  robodyn::python::bind_elastic(m);
  robodyn::python::bind_analysis(m);
  robodyn::python::bind_closed_chain(m);  // before simulate_closed_chain names its ClosedChain
  robodyn::python::bind_simulation(m);
  robodyn::python::bind_task_space(m);
  robodyn::python::bind_derivatives(m);
  robodyn::python::bind_parallel(m);
  robodyn::python::bind_serialization(m);  // after the classes it pickles
}
