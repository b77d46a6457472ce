#pragma once
// numpy arrays <-> the vectors the hquad API takes and the meshes it returns.
// Input arrays are read in place through their strides (float32/float64,
// int32/int64, C or Fortran order, any slicing), so no numpy copy is made;
// every problem is an hquad::InputError naming the argument.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>
#include <vector>

#include "hquad/hquad.h"

namespace hquad_py {

namespace py = pybind11;

/// The name the arrays stand under in messages and reports (the "file").
inline const char* const kArraysName = "<arrays>";

/// 3 coordinates per vertex from an (n, 3) float32 or float64 array (or
/// anything numpy turns into one). Throws InputError for another shape or
/// dtype, or no vertex.
std::vector<double> vertices_from_array(const py::handle& V, const char* what);

/// Faces from an (m, k) integer array (k >= 3; int32, int64, uint32, uint64)
/// or a sequence of index sequences (polygons of any size). Throws
/// InputError for another shape or dtype, a negative or too large index, or
/// no face. Ranges against the vertex count are checked by the library.
std::vector<std::vector<hquad::Index>> faces_from_object(const py::handle& F, const char* what);

/// One float64 per vertex from a 1-D array of n values (a field). Throws
/// OptionError for another shape or a non-number dtype.
std::vector<double> values_from_array(const py::handle& u, const char* what);

/// (n, 3) float64 array of the mesh's positions.
py::array_t<double> vertices_to_array(const hquad::PolyMesh& mesh);
/// The faces as CSR: offsets (#F + 1) and indices, both int64.
py::array_t<std::int64_t> face_offsets_array(const hquad::PolyMesh& mesh);
py::array_t<std::int64_t> face_indices_array(const hquad::PolyMesh& mesh);
/// (m, k) int64 array when every face has k corners, else a list of 1-D arrays.
py::object faces_to_object(const hquad::PolyMesh& mesh);

/// A 1-D int64 array of the values.
py::array_t<std::int64_t> index_array(const std::vector<hquad::Index>& values);
/// A 1-D float64 array of the values.
py::array_t<double> double_array(const std::vector<double>& values);

}  // namespace hquad_py
