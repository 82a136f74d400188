// PYBIND11_MODULE(forage): the module's entry point and its error mapping.
#include <pybind11/pybind11.h>

#include "core/build_info.hpp"
#include "core/input_error.hpp"
#include "ga/problem.hpp"
#include "python/module.hpp"

namespace py = pybind11;

PYBIND11_MODULE(forage, module) {
  module.doc() =
      "forage: the robot-swarm foraging simulator (CPFA, ADMA, DDSA) as a fitness function.\n\n"
      "Thin over the C++ libraries behind the `forage` command line: the same validation (bad input\n"
      "raises ValueError naming the key and what was expected), the same seeds and bit-identical\n"
      "results to `forage evaluate`.";
  module.attr("__version__") = forage::forage_version();
  module.attr("__commit__") = forage::forage_commit();  // the source the module was built from
  // Bad input (a file, a setting, a name) is the caller's ValueError, as the
  // command line's exit status 2; std::invalid_argument maps to ValueError already.
  py::register_exception_translator([](std::exception_ptr failure) {
    try {
      if (failure) std::rethrow_exception(failure);
    } catch (const forage::InputError& error) {
      PyErr_SetString(PyExc_ValueError, error.what());
    }
  });
  forage::python::bind_inputs(module);
  forage::python::bind_runs(module);
  forage::python::bind_statistics(module);
  forage::python::bind_replays(module);
}
