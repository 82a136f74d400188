#pragma once
// The pieces of the `forage` Python module, one function per file, each adding
// its bindings to the module. Everything here is a thin layer: the work, and
// every validation, is done by the C++ libraries the command line uses.
#include <pybind11/pybind11.h>

#include "sim/scenario.hpp"
#include "sim/strategy.hpp"

namespace forage::python {

// Genome spec, strategies (files in and out), scenarios, distributions.
void bind_inputs(pybind11::module_& module);
// evaluate() and trace().
void bind_runs(pybind11::module_& module);
// The comparison statistics.
void bind_statistics(pybind11::module_& module);
// read_replay().
void bind_replays(pybind11::module_& module);

// The scenario a Python call runs on: a forage.Scenario, or None for the default.
const sim::Scenario& scenario_or_default(const pybind11::object& scenario);
// A CPFA strategy from one genome (7 values, each within its gene's bounds);
// ValueError naming the gene otherwise. `where` names the genome ("genome 3").
sim::CpfaParameters parameters_from_genome(const double* values, pybind11::ssize_t count, const std::string& where);

}  // namespace forage::python
