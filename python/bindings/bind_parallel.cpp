// The number of threads of batch evaluations (for_each_sample in bindings.hpp): a module-wide
// default, and a setting of the calling thread that overrides it (a Robot method's threads=).
#include <optional>

#include <pybind11/stl.h>

#include "bindings.hpp"

namespace robodyn::python {

using namespace pybind11::literals;

namespace {

std::atomic<int> default_threads(1);
thread_local int calling_thread_threads = 0;  // 0: the default applies

int checked_threads(int n, const char* name) {
  if (n < 1)
    throw std::invalid_argument(std::string(name) + " must be a positive number of threads, got " + std::to_string(n));
  return n;
}

}  // namespace

int batch_threads() { return calling_thread_threads > 0 ? calling_thread_threads : default_threads.load(); }

void bind_parallel(py::module_& m) {
  m.def(
      "set_num_threads", [](int n) { default_threads = checked_threads(n, "set_num_threads: n"); }, "n"_a,
      "Sets the default number of threads of every batch (*_batch) call: the T samples are split into n "
      "contiguous chunks, one thread and workspace each, with results identical to one thread. Default 1.");
  m.def(
      "get_num_threads", [] { return default_threads.load(); },
      "The default number of threads of batch calls (set_num_threads).");
  m.def(
      "set_batch_threads",
      [](std::optional<int> n) {
        const std::optional<int> previous =
            calling_thread_threads > 0 ? std::optional<int>(calling_thread_threads) : std::nullopt;
        calling_thread_threads = n ? checked_threads(*n, "threads") : 0;
        return previous;
      },
      "n"_a,
      "Sets the number of threads of the batches this (Python) thread starts, overriding the default; None "
      "restores the default. Returns the previous setting (robodyn.threads(n) is the context manager).");
}

}  // namespace robodyn::python
