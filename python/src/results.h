#pragma once
// The objects the module returns: a field (hquad.field) and a remesh result
// (hquad.remesh), plain values holding numpy arrays and the report dicts.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>

namespace hquad_py {

namespace py = pybind11;

/// hquad.Field: the harmonic field on the input vertices and its critical points.
struct FieldValue {
  py::array_t<double> u;  ///< per input vertex (NaN where preparation dropped a vertex)
  py::array_t<std::int64_t> minima, maxima, saddles;  ///< input vertex indices
  bool morse_ok = false;
  py::dict constraints;  ///< the constraints used, as the constraint file's dict
  py::dict report;       ///< the object of `hquad field --json`
};

/// hquad.RemeshResult: the output polygon mesh and its report.
struct RemeshValue {
  py::array_t<double> V;                   ///< (k, 3) float64
  py::array_t<std::int64_t> face_offsets;  ///< #F + 1
  py::array_t<std::int64_t> face_indices;  ///< corners of every face, CCW
  py::dict report;                         ///< the object of `--report`

  /// The faces as a list of 1-D index arrays (views into face_indices).
  py::list faces() const;
  /// (m, k) array when every face has `k` corners; ValueError otherwise.
  py::array_t<std::int64_t> uniform_faces(std::int64_t k, const char* helper, const char* hint) const;
};

/// Registers hquad.Field and hquad.RemeshResult.
void register_results(py::module_& m);

}  // namespace hquad_py
