#include "results.h"

#include <map>
#include <string>

namespace hquad_py {

py::list RemeshValue::faces() const {
  py::list out;
  const auto off = face_offsets.unchecked<1>();
  for (py::ssize_t f = 0; f + 1 < off.shape(0); ++f)
    out.append(face_indices[py::slice(off(f), off(f + 1), 1)]);
  return out;
}

py::array_t<std::int64_t> RemeshValue::uniform_faces(std::int64_t k, const char* helper, const char* hint) const {
  const auto off = face_offsets.unchecked<1>();
  std::map<std::int64_t, std::int64_t> other;  // face size -> count, of the faces that are not k-gons
  for (py::ssize_t f = 0; f + 1 < off.shape(0); ++f)
    if (off(f + 1) - off(f) != k) ++other[off(f + 1) - off(f)];
  if (!other.empty()) {
    std::string sizes;
    for (const auto& [size, count] : other)
      sizes += (sizes.empty() ? "" : ", ") + std::to_string(count) + " with " + std::to_string(size) + " corners";
    throw py::value_error(std::string(helper) + "(): not every face has " + std::to_string(k) + " corners (" + sizes +
                          "); " + hint);
  }
  return face_indices.attr("reshape")(py::make_tuple(off.shape(0) - 1, k)).cast<py::array_t<std::int64_t>>();
}

void register_results(py::module_& m) {
  py::class_<FieldValue>(m, "Field",
                         "The harmonic field of hquad.field(): u per input vertex and its critical points.")
      .def_readonly("u", &FieldValue::u,
                    "float64 array, one value per input vertex (NaN at vertices the mesh preparation dropped)")
      .def_readonly("minima", &FieldValue::minima, "int64 array of the input vertices that are minima")
      .def_readonly("maxima", &FieldValue::maxima, "int64 array of the input vertices that are maxima")
      .def_readonly("saddles", &FieldValue::saddles, "int64 array of the input vertices that are saddles")
      .def_readonly("morse_ok", &FieldValue::morse_ok,
                    "True when the critical points satisfy the Morse relation on every component")
      .def_readonly("constraints", &FieldValue::constraints,
                    "The constraints used, as the constraint file's dict (input vertex numbering)")
      .def_readonly("report", &FieldValue::report, "The dict `hquad field --json` prints")
      .def("__repr__", [](const FieldValue& f) {
        return "<hquad.Field: " + std::to_string(f.u.shape(0)) + " vertices, " + std::to_string(f.minima.shape(0)) +
               " minima, " + std::to_string(f.maxima.shape(0)) + " maxima, " + std::to_string(f.saddles.shape(0)) +
               " saddles" + (f.morse_ok ? "" : ", Morse check failed") + ">";
      });

  py::class_<RemeshValue>(m, "RemeshResult", "The quad-dominant mesh of hquad.remesh() and its report.")
      .def_readonly("V", &RemeshValue::V, "(k, 3) float64 array of the output vertices (on the input surface)")
      .def_readonly("face_offsets", &RemeshValue::face_offsets,
                    "int64 array of #faces + 1 offsets into face_indices (CSR): face f is "
                    "face_indices[face_offsets[f]:face_offsets[f + 1]]")
      .def_readonly("face_indices", &RemeshValue::face_indices,
                    "int64 array of the corners of every face, counter-clockwise")
      .def_property_readonly("faces", &RemeshValue::faces,
                             "The faces as a list of int64 index arrays (polygons of any size)")
      .def_readonly("report", &RemeshValue::report, "The dict `hquad remesh --report` writes")
      .def(
          "quads",
          [](const RemeshValue& r) {
            return r.uniform_faces(4, "quads", "remesh with quads_only=True for an all-quad output, or use faces / "
                                                 "face_offsets");
          },
          "(m, 4) int64 array of the faces when every face is a quad; ValueError naming the other face sizes "
          "otherwise")
      .def(
          "triangles",
          [](const RemeshValue& r) {
            return r.uniform_faces(3, "triangles", "remesh with triangulate=True for an all-triangle output");
          },
          "(m, 3) int64 array of the faces when every face is a triangle (triangulate=True); ValueError otherwise")
      .def("__repr__", [](const RemeshValue& r) {
        return "<hquad.RemeshResult: " + std::to_string(r.V.shape(0)) + " vertices, " +
               std::to_string(r.face_offsets.shape(0) - 1) + " faces>";
      });
}

}  // namespace hquad_py
