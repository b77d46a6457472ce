#pragma once
// The Python exceptions of the module, mirroring src/hquad/errors.h, and the
// translator that raises them from the library's C++ exceptions with the
// library's message.
#include <pybind11/pybind11.h>

namespace hquad_py {

/// Adds Error, InputError, TopologyError, ConstraintError, OptionError,
/// IoError, OutputError, SolverError and InternalError to `m` and registers
/// the translation of hquad's C++ exceptions to them.
void register_exceptions(pybind11::module_& m);

}  // namespace hquad_py
