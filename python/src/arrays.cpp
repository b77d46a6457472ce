#include "arrays.h"

#include <cstring>
#include <limits>

namespace hquad_py {
namespace {

using hquad::Index;
using hquad::InputError;

std::string dtype_name(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) s += (k ? ", " : "") + std::to_string(a.shape(k));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// A numpy array of `h` without copying when it is one already; other
// array-likes (lists) are converted, to `dtype` when given.
py::array as_array(const py::handle& h, const char* what, const char* dtype = nullptr) {
  if (py::isinstance<py::array>(h)) return py::reinterpret_borrow<py::array>(h);
  if (h.is_none()) throw InputError(std::string(what) + " must be a numpy array, not None");
  try {
    const py::object asarray = py::module_::import("numpy").attr("asarray");
    py::object a = dtype ? asarray(h, py::arg("dtype") = dtype) : asarray(h);
    // None, strings and ragged lists become object or text arrays: not numbers
    if (py::isinstance<py::array>(a)) {
      const char kind = py::reinterpret_borrow<py::array>(a).dtype().kind();
      if (kind != 'O' && kind != 'U' && kind != 'S') return py::reinterpret_borrow<py::array>(a);
    }
  } catch (const py::error_already_set&) {
  }
  throw InputError(std::string(what) + " must be a numpy array or convertible to one, not " +
                   py::str(py::type::handle_of(h).attr("__name__")).cast<std::string>());
}

void check_native_order(const py::array& a, const char* what) {
  const std::string order = py::str(a.dtype().attr("byteorder")).cast<std::string>();
  if (order == ">")  // this build runs on little-endian machines only
    throw InputError(std::string(what) + " has a non-native byte order (" + dtype_name(a) + "); use " + what +
                     ".astype(" + (a.dtype().kind() == 'f' ? "float" : "int") + ")");
}

// Element (i, j) of a 2-D (or i of a 1-D) array read through its strides.
template <class T>
T element(const py::array& a, py::ssize_t i, py::ssize_t j) {
  const char* p = static_cast<const char*>(a.data()) + i * a.strides(0) + (a.ndim() > 1 ? j * a.strides(1) : 0);
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

template <class T>
Index checked_index(T value, const char* what, std::size_t f, std::size_t k) {
  if constexpr (std::numeric_limits<T>::is_signed) {
    if (value < 0)
      throw InputError(std::string(what) + ": face " + std::to_string(f) + " has the negative index " +
                       std::to_string(value) + " at corner " + std::to_string(k));
  }
  if (static_cast<std::uint64_t>(value) >= std::uint64_t(hquad::kInvalid))
    throw InputError(std::string(what) + ": face " + std::to_string(f) + " has the index " + std::to_string(value) +
                     ", beyond what a mesh can hold");
  return static_cast<Index>(value);
}

bool is_index_dtype(const py::array& a) {
  const char kind = a.dtype().kind();
  const auto size = a.dtype().itemsize();
  return (kind == 'i' || kind == 'u') && (size == 4 || size == 8);
}

// Row f of an integer array (2-D: row f; 1-D: the whole array as face f).
std::vector<Index> index_row(const py::array& a, py::ssize_t row, const char* what, std::size_t f) {
  const bool two_d = a.ndim() == 2;
  const py::ssize_t n = two_d ? a.shape(1) : a.shape(0);
  std::vector<Index> out(static_cast<std::size_t>(n));
  const char kind = a.dtype().kind();
  const bool wide = a.dtype().itemsize() == 8;
  for (py::ssize_t k = 0; k < n; ++k) {
    const py::ssize_t i = two_d ? row : k, j = two_d ? k : 0;
    if (kind == 'i')
      out[k] = wide ? checked_index(element<std::int64_t>(a, i, j), what, f, k)
                    : checked_index(element<std::int32_t>(a, i, j), what, f, k);
    else
      out[k] = wide ? checked_index(element<std::uint64_t>(a, i, j), what, f, k)
                    : checked_index(element<std::uint32_t>(a, i, j), what, f, k);
  }
  return out;
}

}  // namespace

std::vector<double> vertices_from_array(const py::handle& V, const char* what) {
  // Lists of coordinates are read as float64 (an integer list is no mistake).
  const py::array a = as_array(V, what, "float64");
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw InputError(std::string(what) + " must have shape (n, 3), not " + shape_text(a));
  if (a.shape(0) == 0) throw InputError(std::string(what) + " has no vertices");
  if (a.dtype().kind() != 'f' || (a.dtype().itemsize() != 4 && a.dtype().itemsize() != 8))
    throw InputError(std::string(what) + " must be a float32 or float64 array, not " + dtype_name(a));
  check_native_order(a, what);
  const py::ssize_t n = a.shape(0);
  std::vector<double> xyz(std::size_t(3 * n));
  const bool single = a.dtype().itemsize() == 4;
  for (py::ssize_t i = 0; i < n; ++i)
    for (py::ssize_t j = 0; j < 3; ++j)
      xyz[std::size_t(3 * i + j)] = single ? double(element<float>(a, i, j)) : element<double>(a, i, j);
  return xyz;
}

std::vector<std::vector<Index>> faces_from_object(const py::handle& F, const char* what) {
  std::vector<std::vector<Index>> faces;
  if (py::isinstance<py::array>(F) && py::reinterpret_borrow<py::array>(F).dtype().kind() != 'O') {
    const py::array a = py::reinterpret_borrow<py::array>(F);
    if (a.ndim() != 2 || a.shape(1) < 3)
      throw InputError(std::string(what) + " must have shape (m, 3) or (m, k) with k >= 3, not " + shape_text(a));
    if (!is_index_dtype(a))
      throw InputError(std::string(what) + " must be an int32 or int64 array, not " + dtype_name(a));
    check_native_order(a, what);
    faces.reserve(std::size_t(a.shape(0)));
    for (py::ssize_t f = 0; f < a.shape(0); ++f) faces.push_back(index_row(a, f, what, std::size_t(f)));
  } else {
    // Polygons of mixed sizes: a sequence of index sequences.
    if (!py::isinstance<py::sequence>(F) || py::isinstance<py::str>(F))
      throw InputError(std::string(what) + " must be an (m, k) integer array or a list of index arrays, not " +
                       py::str(py::type::handle_of(F).attr("__name__")).cast<std::string>());
    const py::sequence seq = py::reinterpret_borrow<py::sequence>(F);
    faces.reserve(seq.size());
    for (std::size_t f = 0; f < seq.size(); ++f) {
      const std::string item = std::string(what) + "[" + std::to_string(f) + "]";
      const py::array a = as_array(seq[f], item.c_str());
      if (a.ndim() != 1)
        throw InputError(item + " must be a 1-D sequence of vertex indices, not of shape " + shape_text(a));
      if (a.shape(0) == 0) {
        faces.emplace_back();  // the library names the face with too few corners
        continue;
      }
      if (!is_index_dtype(a))
        throw InputError(item + " must hold integer vertex indices, not " + dtype_name(a));
      check_native_order(a, item.c_str());
      faces.push_back(index_row(a, 0, what, f));
    }
  }
  if (faces.empty()) throw InputError(std::string(what) + " has no faces");
  return faces;
}

std::vector<double> values_from_array(const py::handle& u, const char* what) {
  py::array a;
  try {
    a = as_array(u, what);
  } catch (const InputError& e) {
    throw hquad::OptionError(e.what());
  }
  const char kind = a.dtype().kind();
  if (a.ndim() != 1 || !(kind == 'f' || kind == 'i' || kind == 'u'))
    throw hquad::OptionError(std::string(what) + " must be a 1-D array of numbers, one per vertex, not " +
                             dtype_name(a) + " of shape " + shape_text(a));
  py::array_t<double, py::array::forcecast> d(a);  // numbers of any width, as the field's doubles
  std::vector<double> out(std::size_t(d.shape(0)));
  for (py::ssize_t i = 0; i < d.shape(0); ++i) out[std::size_t(i)] = d.at(i);
  return out;
}

py::array_t<double> vertices_to_array(const hquad::PolyMesh& mesh) {
  const py::ssize_t n = py::ssize_t(mesh.num_vertices());
  py::array_t<double> out({n, py::ssize_t(3)});
  double* p = out.mutable_data();
  for (py::ssize_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) p[3 * i + k] = mesh.positions[std::size_t(i)][k];
  return out;
}

py::array_t<std::int64_t> face_offsets_array(const hquad::PolyMesh& mesh) {
  py::array_t<std::int64_t> out(py::ssize_t(mesh.face_start.size()));
  std::int64_t* p = out.mutable_data();
  for (std::size_t i = 0; i < mesh.face_start.size(); ++i) p[i] = mesh.face_start[i];
  return out;
}

py::array_t<std::int64_t> face_indices_array(const hquad::PolyMesh& mesh) { return index_array(mesh.face_vertices); }

py::object faces_to_object(const hquad::PolyMesh& mesh) {
  const std::size_t m = mesh.num_faces();
  bool uniform = m > 0;
  for (std::size_t f = 1; f < m && uniform; ++f) uniform = mesh.face_size(f) == mesh.face_size(0);
  if (uniform) {
    const py::ssize_t k = mesh.face_size(0);
    py::array_t<std::int64_t> out({py::ssize_t(m), k});
    std::int64_t* p = out.mutable_data();
    for (std::size_t i = 0; i < mesh.face_vertices.size(); ++i) p[i] = mesh.face_vertices[i];
    return std::move(out);
  }
  py::list faces;
  for (std::size_t f = 0; f < m; ++f)
    faces.append(index_array(std::vector<Index>(mesh.face(f), mesh.face(f) + mesh.face_size(f))));
  return std::move(faces);
}

py::array_t<std::int64_t> index_array(const std::vector<Index>& values) {
  py::array_t<std::int64_t> out(py::ssize_t(values.size()));
  std::int64_t* p = out.mutable_data();
  for (std::size_t i = 0; i < values.size(); ++i) p[i] = values[i];
  return out;
}

py::array_t<double> double_array(const std::vector<double>& values) {
  py::array_t<double> out(py::ssize_t(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

}  // namespace hquad_py
