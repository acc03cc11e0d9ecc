// Closed chains (closed_chain.hpp): the loop constraints, the chain and its workspace, and the
// closed-chain functions, each as name(chain, data, ...) for one sample and name_batch(chain,
// ...) for every row of (T, n) inputs (q_guess: one (N,) guess for every row).
#include <array>
#include <utility>

#include <pybind11/stl.h>

#include "bindings.hpp"

namespace robodyn::python {

using namespace pybind11::literals;

namespace {

// What an input holds: tree coordinates (N), actuated ones (n_a), or the Newton guess (N, one per call)
enum class Kind { Tree, Actuated, Guess };
struct Input {
  const char* name;
  Kind kind;
};

template <typename T, std::size_t>
using Same = T;

Index extent(const ClosedChain& chain, Kind kind) { return kind == Kind::Actuated ? chain.dof() : chain.tree_dof(); }

void check_workspace(const ClosedChain& chain, const ClosedChainData& data) {
  if (data.K.cols() != chain.tree_dof() || data.W.cols() != chain.dof() || data.phi.size() != chain.constraints())
    throw std::invalid_argument("data was built for another closed chain: build ClosedChainData(chain) again");
}

py::array_t<double> result(const VectorXd& v) { return to_array(v, true); }
py::array_t<double> result(const MatrixXd& M) { return to_array(M); }

// Copies one result into row t of a batch output (t * size entries in)
void store(const VectorXd& v, double* out, Index t) { Eigen::Map<VectorXd>(out + t * v.size(), v.size()) = v; }
void store(const MatrixXd& M, double* out, Index t) { OutRows(out + t * M.size(), M.rows(), M.cols()) = M; }

// Binds eval(chain, data, inputs...) as `name` and `name_batch`; shape(chain): the result's shape
template <std::size_t... I, typename Eval, typename Shape>
void def_chain_function(py::module_& m, const char* name, std::index_sequence<I...>,
                        std::array<Input, sizeof...(I)> in, Eval eval, Shape shape, const char* doc) {
  m.def(
      name,
      [in, eval](const ClosedChain& chain, ClosedChainData& data, Same<const Array&, I>... a) {
        check_workspace(chain, data);
        return result(eval(chain, data, vector_arg(a, in[I].name, extent(chain, in[I].kind))...));
      },
      py::arg("chain"), py::arg("data"), py::arg(in[I].name)..., doc);
  m.def(
      (std::string(name) + "_batch").c_str(),
      [in, eval, shape](const ClosedChain& chain, Same<const Array&, I>... a) {
        // the first input gives T; the guess is one (N,) vector
        const std::array<const Array*, sizeof...(I)> arrays{&a...};
        check_array(*arrays[0], in[0].name, {-1, extent(chain, in[0].kind)});
        const Index T = arrays[0]->shape(0);
        for (std::size_t k = 0; k < arrays.size(); ++k)
          check_array(*arrays[k], in[k].name,
                      in[k].kind == Kind::Guess ? std::initializer_list<Index>{chain.tree_dof()}
                                                : std::initializer_list<Index>{T, extent(chain, in[k].kind)});
        auto row = [&](std::size_t k, Index t) {
          const Index n = extent(chain, in[k].kind);
          return Vector(arrays[k]->data() + (in[k].kind == Kind::Guess ? 0 : t * n), n);
        };
        std::vector<Index> dims = shape(chain);
        dims.insert(dims.begin(), T);
        py::array_t<double> out = new_array(dims);
        double* y = out.mutable_data();
        for_each_sample<ClosedChainData>(chain, T,
                                         [&](ClosedChainData& data, Index t) { store(eval(chain, data, row(I, t)...), y, t); });
        return out;
      },
      py::arg("chain"), py::arg(in[I].name)..., batch_doc(doc).c_str());
}

template <std::size_t K, typename Eval, typename Shape>
void def_chain_function(py::module_& m, const char* name, std::array<Input, K> in, Eval eval, Shape shape,
                        const char* doc) {
  def_chain_function(m, name, std::make_index_sequence<K>(), in, eval, shape, doc);
}

// (3, k) directions from a (k, 3) array of rows
Matrix3Xd directions_arg(const Array& rows) {
  check_array(rows, "directions", {-1, 3});
  return Samples(rows.data(), rows.shape(0), 3).transpose();
}

void bind_types(py::module_& m) {
  py::class_<LoopConstraint>(m, "LoopConstraint",
                             "The origins of frames frame_a and frame_b coincide along `directions` (k, 3), rows "
                             "in base coordinates (k = 0: chosen by ClosedChain).")
      .def(py::init([](int frame_a, int frame_b, const Array& directions) {
             return LoopConstraint{frame_a, frame_b, directions_arg(directions)};
           }),
           "frame_a"_a, "frame_b"_a, "directions"_a)
      .def_readonly("frame_a", &LoopConstraint::frame_a)
      .def_readonly("frame_b", &LoopConstraint::frame_b)
      .def_property_readonly("directions",
                             [](const LoopConstraint& l) { return to_array(MatrixXd(l.directions.transpose())); });
  py::class_<ClosedChainOptions>(m, "ClosedChainOptions",
                                 "Baumgarte stabilisation phi'' + 2 alpha phi' + beta^2 phi = 0, and Newton's "
                                 "tolerance (relative to the chain's length scale) and iterations.")
      .def(py::init([](double alpha, double beta, double tolerance, int max_iterations) {
             return ClosedChainOptions{alpha, beta, tolerance, max_iterations};
           }),
           "alpha"_a = 10.0, "beta"_a = 10.0, "tolerance"_a = 1e-12, "max_iterations"_a = 50)
      .def_readonly("alpha", &ClosedChainOptions::alpha)
      .def_readonly("beta", &ClosedChainOptions::beta)
      .def_readonly("tolerance", &ClosedChainOptions::tolerance)
      .def_readonly("max_iterations", &ClosedChainOptions::max_iterations);
  py::class_<ClosedChain>(m, "ClosedChain",
                          "A tree model (copied) closed by loop constraints, with its actuated coordinates.")
      .def(py::init<Model, std::vector<LoopConstraint>, std::vector<int>, const ClosedChainOptions&>(), "model"_a,
           "loops"_a, "actuated"_a, py::arg_v("options", ClosedChainOptions{}, "ClosedChainOptions()"))
      .def_property_readonly(
          "model", [](const ClosedChain& c) { return c.model(); }, "A copy of the tree model.")
      .def_property_readonly("loops", &ClosedChain::loops, "The loops, with their (orthonormal) directions.")
      .def_property_readonly("actuated", &ClosedChain::actuated, "Indices of the actuated coordinates.")
      .def_property_readonly("passive", &ClosedChain::passive, "Indices of the passive coordinates.")
      .def_property_readonly("options", &ClosedChain::options)
      .def_property_readonly("dof", &ClosedChain::dof, "n_a, the independent (actuated) coordinates.")
      .def_property_readonly("tree_dof", &ClosedChain::tree_dof, "N, the tree coordinates.")
      .def_property_readonly("constraints", &ClosedChain::constraints, "m = N - n_a.")
      .def_property_readonly("length_scale", &ClosedChain::length_scale, "Newton's length scale (m).");
  py::class_<ClosedChainData>(m, "ClosedChainData", "Workspace of the closed-chain functions for one chain.")
      .def(py::init<const ClosedChain&>(), "chain"_a)
      .def_property_readonly(
          "loop_forces", [](const ClosedChainData& d) { return to_array(d.lambda, true); },
          "lambda (m,) of the last closed_chain_dynamics: M qdd + h = S tau_a + K^T lambda.");
}

void bind_loop_functions(py::module_& m) {
  const auto tree_vector = [](const ClosedChain& c) { return std::vector<Index>{c.tree_dof()}; };
  const auto constraints = [](const ClosedChain& c) { return std::vector<Index>{c.constraints()}; };
  def_chain_function<1>(
      m, "loop_residual", {{{"q", Kind::Tree}}},
      [](const ClosedChain& c, ClosedChainData& d, const Vector& q) -> const VectorXd& {
        return loop_residual(c, d, q);
      },
      constraints, "phi(q) (m,): the loop-closure error D^T (p_a - p_b) of every loop.");
  def_chain_function<1>(
      m, "loop_jacobian", {{{"q", Kind::Tree}}},
      [](const ClosedChain& c, ClosedChainData& d, const Vector& q) -> const MatrixXd& {
        return loop_jacobian(c, d, q);
      },
      [](const ClosedChain& c) { return std::vector<Index>{c.constraints(), c.tree_dof()}; },
      "K(q) = dphi/dq (m, N).");
  def_chain_function<2>(
      m, "loop_acceleration_bias", {{{"q", Kind::Tree}, {"qd", Kind::Tree}}},
      [](const ClosedChain& c, ClosedChainData& d, const Vector& q, const Vector& qd) -> const VectorXd& {
        return loop_acceleration_bias(c, d, q, qd);
      },
      constraints, "Kdot qd (m,): phi'' = K qdd + Kdot qd.");
  def_chain_function<2>(
      m, "solve_positions", {{{"q_act", Kind::Actuated}, {"q_guess", Kind::Guess}}},
      [](const ClosedChain& c, ClosedChainData& d, const Vector& q_act, const Vector& guess) -> const VectorXd& {
        return solve_positions(c, d, q_act, guess);
      },
      tree_vector,
      "q (N,) closing every loop with the actuated coordinates q_act, by Newton from q_guess (N,) (ValueError "
      "without convergence or at a singular configuration).");
  def_chain_function<1>(
      m, "velocity_map", {{{"q", Kind::Tree}}},
      [](const ClosedChain& c, ClosedChainData& d, const Vector& q) -> const MatrixXd& {
        return velocity_map(c, d, q);
      },
      [](const ClosedChain& c) { return std::vector<Index>{c.tree_dof(), c.dof()}; },
      "W = dq/dq_a (N, n_a) at a closed configuration q: qd = W qd_a.");
}

void bind_dynamics_functions(py::module_& m) {
  const auto actuated = [](const ClosedChain& c) { return std::vector<Index>{c.dof()}; };
  def_chain_function<3>(
      m, "assemble", {{{"q_act", Kind::Actuated}, {"qd_act", Kind::Actuated}, {"q_guess", Kind::Guess}}},
      [](const ClosedChain& c, ClosedChainData& d, const Vector& q_act, const Vector& qd_act,
         const Vector& guess) -> const VectorXd& { return assemble(c, d, q_act, qd_act, guess); },
      [](const ClosedChain& c) { return std::vector<Index>{2 * c.tree_dof()}; },
      "The closed state x = [q, qd] (2N,) of the actuated (q_act, qd_act), Newton from q_guess.");
  def_chain_function<2>(
      m, "closed_chain_mass_matrix", {{{"q_act", Kind::Actuated}, {"q_guess", Kind::Guess}}},
      [](const ClosedChain& c, ClosedChainData& d, const Vector& q_act, const Vector& guess) -> const MatrixXd& {
        return closed_chain_mass_matrix(c, d, q_act, guess);
      },
      [](const ClosedChain& c) { return std::vector<Index>{c.dof(), c.dof()}; },
      "M_closed = W^T M W (n_a, n_a) at the actuated q_act.");
  def_chain_function<4>(
      m, "closed_chain_forward_dynamics",
      {{{"q_act", Kind::Actuated}, {"qd_act", Kind::Actuated}, {"tau_act", Kind::Actuated}, {"q_guess", Kind::Guess}}},
      [](const ClosedChain& c, ClosedChainData& d, const Vector& q_act, const Vector& qd_act, const Vector& tau,
         const Vector& guess) -> const VectorXd& {
        return closed_chain_forward_dynamics(c, d, q_act, qd_act, tau, guess);
      },
      actuated, "qdd_a (n_a,) of the closed chain under actuated torques tau_act (projected form).");
  def_chain_function<4>(
      m, "closed_chain_inverse_dynamics",
      {{{"q_act", Kind::Actuated}, {"qd_act", Kind::Actuated}, {"qdd_act", Kind::Actuated}, {"q_guess", Kind::Guess}}},
      [](const ClosedChain& c, ClosedChainData& d, const Vector& q_act, const Vector& qd_act, const Vector& qdd,
         const Vector& guess) -> const VectorXd& {
        return closed_chain_inverse_dynamics(c, d, q_act, qd_act, qdd, guess);
      },
      actuated, "tau_a (n_a,): the actuator torques of the motion (q_act, qd_act, qdd_act).");
  def_chain_function<3>(
      m, "closed_chain_dynamics", {{{"q", Kind::Tree}, {"qd", Kind::Tree}, {"tau_act", Kind::Actuated}}},
      [](const ClosedChain& c, ClosedChainData& d, const Vector& q, const Vector& qd,
         const Vector& tau) -> const VectorXd& { return closed_chain_dynamics(c, d, q, qd, tau); },
      [](const ClosedChain& c) { return std::vector<Index>{c.tree_dof()}; },
      "qdd (N,) of the constrained tree at any state (q, qd): KKT with Baumgarte stabilisation; the loop "
      "forces of a single call are in data.loop_forces.");
}

}  // namespace

void bind_closed_chain(py::module_& m) {
  bind_types(m);
  m.def("base_coordinates", &base_coordinates, "model"_a,
        "The coordinates of the joints carried by the base (the default actuated coordinates).");
  bind_loop_functions(m);
  bind_dynamics_functions(m);
}

}  // namespace robodyn::python
