#include "exceptions.h"

#include "hquad/hquad.h"

namespace hquad_py {
namespace {

namespace py = pybind11;

// The exception classes, created once per interpreter at import; the module
// holds a reference to each, so these pointers stay valid.
struct Classes {
  PyObject* error = nullptr;
  PyObject* input = nullptr;
  PyObject* topology = nullptr;
  PyObject* constraint = nullptr;
  PyObject* option = nullptr;
  PyObject* io = nullptr;
  PyObject* output = nullptr;
  PyObject* solver = nullptr;
  PyObject* internal = nullptr;
};
Classes& classes() {
  static Classes c;
  return c;
}

PyObject* make(py::module_& m, const char* name, const char* doc, PyObject* base, PyObject* builtin) {
  const std::string full = std::string("hquad.") + name;
  py::object bases = builtin ? py::reinterpret_steal<py::object>(PyTuple_Pack(2, base, builtin))
                             : py::reinterpret_steal<py::object>(PyTuple_Pack(1, base));
  PyObject* cls = PyErr_NewExceptionWithDoc(full.c_str(), doc, bases.ptr(), nullptr);
  if (!cls) throw py::error_already_set();
  m.add_object(name, py::reinterpret_steal<py::object>(cls));
  return cls;
}

}  // namespace

void register_exceptions(py::module_& m) {
  Classes& c = classes();
  c.error = make(m, "Error", "Base of every hquad error; the message says what is wrong and where.",
                 PyExc_Exception, nullptr);
  c.input = make(m, "InputError",
                 "A malformed input: a bad file, or arrays of the wrong shape or dtype, with NaN, an index out of "
                 "range or nothing in them.",
                 c.error, PyExc_ValueError);
  c.topology = make(m, "TopologyError",
                    "The mesh cannot be made a manifold without guessing (non-manifold edge, non-orientable part).",
                    c.error, PyExc_ValueError);
  c.constraint = make(m, "ConstraintError",
                      "Bad constraints: a missing vertex, an unclosed loop, too few distinct values, bad JSON.",
                      c.error, PyExc_ValueError);
  c.option = make(m, "OptionError", "A bad option value (spacing <= 0, NaN, unknown weights, a field of another mesh).",
                  c.error, PyExc_ValueError);
  c.io = make(m, "IoError", "A file that could not be opened, read or written.", c.error, PyExc_OSError);
  c.output = make(m, "OutputError", "An output path that cannot be written (missing folder, unknown extension).",
                  c.io, nullptr);
  c.solver = make(m, "SolverError", "A sparse factorisation or solve failed.", c.error, PyExc_RuntimeError);
  c.internal = make(m, "InternalError", "An internal invariant broke: a bug in hquad, never the user's fault.",
                    c.error, PyExc_RuntimeError);
  // Throws the library's C++ exception of that name: the tests check the
  // translation of every class with it, also of those (SolverError,
  // IoError on reading) no portable input provokes.
  m.def(
      "_raise_library_error",
      [](const std::string& kind, const std::string& message) {
        if (kind == "InputError") throw hquad::InputError(message);
        if (kind == "TopologyError") throw hquad::TopologyError(message);
        if (kind == "ConstraintError") throw hquad::ConstraintError(message);
        if (kind == "OptionError") throw hquad::OptionError(message);
        if (kind == "OutputError") throw hquad::api::OutputError(message);
        if (kind == "IoError") throw hquad::IoError(message);
        if (kind == "SolverError") throw hquad::SolverError(message);
        if (kind == "InternalError") throw hquad::InternalError(message);
        if (kind == "Error") throw hquad::Error(message);
        throw py::value_error("no hquad error class '" + kind + "'");
      },
      py::arg("kind"), py::arg("message"),
      "Raises the library's C++ exception `kind` with `message` through the translation (for tests).");
  py::register_exception_translator([](std::exception_ptr p) {
    const Classes& k = classes();
    try {
      if (p) std::rethrow_exception(p);
    } catch (const hquad::InputError& e) {
      PyErr_SetString(k.input, e.what());
    } catch (const hquad::TopologyError& e) {
      PyErr_SetString(k.topology, e.what());
    } catch (const hquad::ConstraintError& e) {
      PyErr_SetString(k.constraint, e.what());
    } catch (const hquad::OptionError& e) {
      PyErr_SetString(k.option, e.what());
    } catch (const hquad::api::OutputError& e) {
      PyErr_SetString(k.output, e.what());
    } catch (const hquad::IoError& e) {
      PyErr_SetString(k.io, e.what());
    } catch (const hquad::SolverError& e) {
      PyErr_SetString(k.solver, e.what());
    } catch (const hquad::InternalError& e) {
      PyErr_SetString(k.internal, e.what());
    } catch (const hquad::Error& e) {
      PyErr_SetString(k.error, e.what());
    }
  });
}

}  // namespace hquad_py
