// The extension module hquad._hquad: the functions of the Python package,
// each a thin call of the API layer (hquad/hquad.h) on numpy arrays. The
// GIL is released while the library works; progress callbacks take it back.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdio>
#include <optional>

#include "arrays.h"
#include "exceptions.h"
#include "results.h"

namespace hquad_py {
namespace {

using namespace hquad;

py::object json_to_python(const api::Json& j) { return py::module_::import("json").attr("loads")(j.dump()); }
py::object json_to_python(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

std::string path_of(const py::handle& path, const char* what) {
  try {
    return py::module_::import("os").attr("fspath")(path).cast<std::string>();
  } catch (const py::error_already_set&) {
    throw OptionError(std::string(what) + " must be a path (str or os.PathLike), not " +
                      py::str(py::type::handle_of(path).attr("__name__")).cast<std::string>());
  } catch (const py::cast_error&) {
    throw OptionError(std::string(what) + " must be a text path, not bytes");
  }
}

// The library's stages forwarded to a Python callable(stage, seconds), and
// its warnings to Python's warnings. The callable is referenced, not copied:
// the library copies its callbacks while the GIL is released, and copying a
// Python object needs the GIL.
api::Progress python_progress(const py::object& callback) {
  if (!callback.is_none() && !PyCallable_Check(callback.ptr()))
    throw OptionError("progress must be a callable(stage, seconds), not " +
                      py::str(py::type::handle_of(callback).attr("__name__")).cast<std::string>());
  api::Progress p;
  const py::object* cb = &callback;
  if (!callback.is_none())
    p.stage = [cb](const std::string& name, double seconds, const std::string&) {
      py::gil_scoped_acquire gil;
      (*cb)(name, seconds);
    };
  p.note = [](const std::string& text) {
    const std::string prefix = "warning: ";
    if (text.rfind(prefix, 0) != 0) return;  // notes that are not warnings are the CLI's progress lines
    py::gil_scoped_acquire gil;
    if (PyErr_WarnEx(PyExc_UserWarning, text.c_str() + prefix.size(), 1) != 0) throw py::error_already_set();
  };
  return p;
}

// "12" for a vertex, "x,y,z" for a position: the text --auto-seed takes.
std::string seed_text(const py::object& seed) {
  if (seed.is_none()) return "";
  if (py::hasattr(seed, "__index__")) {
    const long long v = py::int_(seed).cast<long long>();
    if (v < 0) throw OptionError("auto_seed must be a vertex index >= 0 or a position (x, y, z), not " + std::to_string(v));
    return std::to_string(v);
  }
  std::vector<double> p;
  try {
    p = seed.cast<std::vector<double>>();
  } catch (const py::cast_error&) {
  }
  if (p.size() != 3) throw OptionError("auto_seed must be a vertex index or a position (x, y, z)");
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g", p[0], p[1], p[2]);
  return buf;
}

// A constraint dict (the JSON file's structure; numpy values allowed) or a
// path to a constraint file, plus the automatic constraints' options.
api::ConstraintRequest constraint_request(const py::object& constraints, const py::object& auto_seed,
                                          const std::optional<double>& cluster_radius, bool diameter) {
  api::ConstraintRequest r;
  if (py::isinstance<py::dict>(constraints)) {
    const py::object to_list = py::cpp_function([](const py::object& o) -> py::object {
      if (py::hasattr(o, "tolist")) return o.attr("tolist")();
      throw py::type_error("a " + py::str(py::type::handle_of(o).attr("__name__")).cast<std::string>() +
                           " is not a JSON value");
    });
    std::string text;
    try {
      text = py::module_::import("json").attr("dumps")(constraints, py::arg("default") = to_list).cast<std::string>();
    } catch (const py::error_already_set& e) {
      throw ConstraintError(std::string("constraints: not a constraint file's structure: ") + e.what());
    }
    api::parse_constraint_json(r, text, "constraints");
  } else if (!constraints.is_none()) {
    api::read_constraint_file(r, path_of(constraints, "constraints"));
  }
  r.diameter = diameter;
  r.auto_seed = seed_text(auto_seed);
  if (cluster_radius) {
    if (!(*cluster_radius > 0))
      throw OptionError("cluster_radius must be a positive distance in model units, not " +
                        std::to_string(*cluster_radius));
    r.cluster_radius = *cluster_radius;
  }
  return r;
}

// Reads the arrays (GIL held), then prepares them (GIL released).
api::LoadedMesh load(const py::handle& V, const py::handle& F, double weld, bool strict,
                     const api::Progress& progress) {
  const std::vector<double> xyz = vertices_from_array(V, "V");
  const std::vector<std::vector<Index>> faces = faces_from_object(F, "F");
  api::LoadOptions lo;
  lo.weld = weld;
  lo.strict = strict;
  py::gil_scoped_release release;
  return api::load_mesh(xyz, faces, kArraysName, lo, progress);
}

py::tuple read_mesh_py(const py::object& path) {
  const std::string p = path_of(path, "path");
  PolyMesh m;
  {
    py::gil_scoped_release release;
    m = hquad::read_mesh(p);
  }
  return py::make_tuple(vertices_to_array(m), faces_to_object(m));
}

void write_mesh_py(const py::object& path, const py::handle& V, const py::handle& faces) {
  const std::string p = path_of(path, "path");
  const PolyMesh m = api::mesh_from_arrays(vertices_from_array(V, "V"), faces_from_object(faces, "faces"), kArraysName);
  py::gil_scoped_release release;
  hquad::write_mesh(p, m);
}

py::object info_py(const py::handle& V, const py::handle& F, double weld, bool strict) {
  const api::LoadedMesh l = load(V, F, weld, strict, {});
  return json_to_python(api::mesh_report(l));
}

FieldValue field_py(const py::handle& V, const py::handle& F, const py::object& constraints, const std::string& weights,
                    const py::object& auto_seed, const std::optional<double>& cluster_radius, bool diameter,
                    double weld, bool strict, const py::object& progress_cb) {
  const api::Progress progress = python_progress(progress_cb);
  const api::ConstraintRequest request = constraint_request(constraints, auto_seed, cluster_radius, diameter);
  api::FieldOptions fo;
  fo.weights = api::parse_weights(weights);
  const api::LoadedMesh l = load(V, F, weld, strict, progress);
  api::ChosenConstraints chosen;
  api::FieldResult r;
  {
    py::gil_scoped_release release;
    chosen = api::choose_constraints(request, l, api::field_cluster_radius(l.prepared), progress);
    r = api::compute_field(l, chosen, fo, progress);
  }
  FieldValue out;
  out.u = double_array(api::field_on_input(l, r.u));
  out.minima = index_array(api::critical_input_vertices(l, r.critical, CriticalKind::Minimum));
  out.maxima = index_array(api::critical_input_vertices(l, r.critical, CriticalKind::Maximum));
  out.saddles = index_array(api::critical_input_vertices(l, r.critical, CriticalKind::Saddle));
  out.morse_ok = r.critical.morse_ok;
  out.constraints = json_to_python(constraints_to_json(api::constraints_as_spec(chosen, l)));
  out.report = json_to_python(api::field_report(l, chosen, fo, r, ""));
  return out;
}

py::object auto_constraints_py(const py::handle& V, const py::handle& F, const py::object& auto_seed,
                               const std::optional<double>& cluster_radius, bool diameter, double weld, bool strict,
                               const py::object& progress_cb) {
  const api::Progress progress = python_progress(progress_cb);
  const api::ConstraintRequest request = constraint_request(py::none(), auto_seed, cluster_radius, diameter);
  const api::LoadedMesh l = load(V, F, weld, strict, progress);
  std::string text;
  {
    py::gil_scoped_release release;
    const api::ChosenConstraints chosen =
        api::choose_constraints(request, l, api::field_cluster_radius(l.prepared), progress);
    text = constraints_to_json(api::constraints_as_spec(chosen, l));
  }
  return json_to_python(text);
}

RemeshValue remesh_py(const py::handle& V, const py::handle& F, const py::object& constraints,
                      const std::optional<long long>& target_vertices,
                      const std::optional<double>& spacing, double alpha, double tau, const std::string& weights,
                      bool features, double feature_angle, bool conforming, bool triangulate, bool keep_t_junctions,
                      const py::object& field, const py::object& progress_cb, const py::object& auto_seed,
                      const std::optional<double>& cluster_radius, bool diameter, double weld, bool strict,
                      const std::string& symmetry, const std::optional<std::vector<double>>& symmetry_plane,
                      double symmetry_tolerance, bool quads_only, const std::string& quads_method,
                      const py::object& sizing, double sizing_scale, double max_deviation, long long max_vertices) {
  const api::Progress progress = python_progress(progress_cb);
  api::RemeshRequest request;
  request.symmetry.axes = symmetry;
  request.symmetry.tolerance = symmetry_tolerance;
  if (symmetry_plane) {
    if (symmetry_plane->size() != 4)
      throw OptionError("symmetry_plane takes 4 numbers (nx, ny, nz, d), not " + std::to_string(symmetry_plane->size()));
    request.symmetry.has_plane = true;
    request.symmetry.plane_normal = Vec3((*symmetry_plane)[0], (*symmetry_plane)[1], (*symmetry_plane)[2]);
    request.symmetry.plane_offset = (*symmetry_plane)[3];
  }
  RemeshOptions& o = request.options;
  o.weights = api::parse_weights(weights);
  o.alpha = alpha;
  o.tau = tau;
  o.features = features;
  o.feature_angle_deg = feature_angle;
  o.conforming = conforming;
  o.triangulate = triangulate;
  o.quads_only = quads_only;
  o.quads_method = api::parse_quads_method(quads_method, quads_only);
  o.join_t_junctions = !keep_t_junctions;
  request.vary = spacing ? api::RunParameter::Spacing : api::RunParameter::TargetVertices;
  if (!sizing.is_none()) request.sizing_values = values_from_array(sizing, "sizing");
  request.sizing_scale = sizing_scale;
  o.max_deviation = max_deviation;
  if (max_vertices < 0) throw OptionError("max_vertices must be >= 0 (0 = 10 times the target)");
  o.max_vertices = std::size_t(max_vertices);
  if (!spacing && !target_vertices) {
    // target_vertices=None: the sizing field as given.
    if (request.sizing_values.empty()) throw OptionError("target_vertices=None needs a sizing field (sizing=)");
    o.target_vertices = 0;
    request.values.clear();
  } else {
    request.values = {{spacing ? *spacing : double(*target_vertices), ""}};
  }
  request.weld = weld;
  request.constraints = constraint_request(constraints, auto_seed, cluster_radius, diameter);
  std::vector<double> field_on_input;
  const bool field_given = !field.is_none();
  if (field_given) {
    if (py::isinstance<FieldValue>(field))
      field_on_input = values_from_array(field.cast<const FieldValue&>().u, "field.u");
    else
      field_on_input = values_from_array(field, "field");
  }
  const std::vector<api::PlannedRun> plan = api::plan_memory_runs(request);
  const api::LoadedMesh l = load(V, F, weld, strict, progress);
  api::RemeshRunsResult result;
  api::Json report;
  {
    py::gil_scoped_release release;
    if (field_given) {
      request.field_values = api::field_from_input(l, field_on_input);
      api::plan_memory_runs(request);  // a given field and constraints options exclude each other
    }
    result = api::compute_runs(l, request, plan, progress);
    report = api::remesh_report(l, request, result, 0);
  }
  const PolyMesh& m = result.runs.front().result.mesh;
  RemeshValue out;
  out.V = vertices_to_array(m);
  out.face_offsets = face_offsets_array(m);
  out.face_indices = face_indices_array(m);
  out.report = json_to_python(report);
  return out;
}

}  // namespace
}  // namespace hquad_py

PYBIND11_MODULE(_hquad, m) {
  namespace py = pybind11;
  using namespace hquad_py;
  using hquad::RemeshOptions;
  const RemeshOptions defaults;
  const double default_weld = hquad::api::LoadOptions().weld;
  const char* const default_weights = hquad::api::weights_name(defaults.weights);

  m.doc() = "hquad: quad-dominant remeshing of triangle meshes with harmonic functions (compiled part).";
  m.attr("__version__") = hquad::version();
  register_exceptions(m);
  register_results(m);

  m.def("read_mesh", &read_mesh_py, py::arg("path"),
        "read_mesh(path) -> (V, F)\n\n"
        "Reads a mesh file (.obj, .off, .ply, .stl; the formats hquad reads) as it is stored: V is an (n, 3)\n"
        "float64 array, F an (m, k) int64 array when every face has k corners, else a list of int64 index\n"
        "arrays. Nothing is welded or repaired. Raises InputError for malformed content or an unknown\n"
        "extension, IoError when the file cannot be read.");
  m.def("write_mesh", &write_mesh_py, py::arg("path"), py::arg("V"), py::arg("faces"),
        "write_mesh(path, V, faces)\n\n"
        "Writes a polygon mesh, the format chosen by the extension (.obj, .off, .ply), atomically: the\n"
        "file is complete or not there. V is (n, 3) float32/float64; faces an (m, k) integer array or a\n"
        "list of index arrays (a RemeshResult's .faces). Doubles are written exactly, so the bytes equal\n"
        "what `hquad remesh` writes for the same mesh. Raises InputError for bad arrays or extension,\n"
        "IoError when the file cannot be written.");
  m.def("info", &info_py, py::arg("V"), py::arg("F"), py::kw_only(), py::arg("weld") = default_weld,
        py::arg("strict") = false,
        "info(V, F, *, weld, strict=False) -> dict\n\n"
        "Prepares the mesh (welds vertices closer than weld times the bounding-box diagonal, repairs,\n"
        "orients; cuts non-manifold edges into sheets, or with strict=True raises TopologyError for\n"
        "one) and returns the dict of `hquad info --json`: counts before and after preparation,\n"
        "components, boundary loops, Euler characteristic, genus, area, diagonal, repairs.");
  m.def("field", &field_py, py::arg("V"), py::arg("F"), py::arg("constraints") = py::none(),
        py::arg("weights") = default_weights, py::arg("auto_seed") = py::none(),
        py::arg("cluster_radius") = py::none(), py::kw_only(), py::arg("diameter") = false,
        py::arg("weld") = default_weld, py::arg("strict") = false, py::arg("progress") = py::none(),
        "field(V, F, constraints=None, weights='cotan', auto_seed=None, cluster_radius=None, *,\n"
        "      diameter=False, weld, strict=False, progress=None) -> Field\n\n"
        "Solves the harmonic field (paper section 4) as `hquad field` does and classifies its critical\n"
        "points. constraints: the constraint file's dict, a path to one, or None for automatic\n"
        "constraints (diameter=True: a minimum and a maximum at the ends of each component's diameter).\n"
        "auto_seed: the input vertex (int) or position (x, y, z) of the automatic minimum;\n"
        "cluster_radius: Poisson maxima closer than this merge (default 5% of the diagonal).\n"
        "weights: 'cotan' or 'mean-value'. progress: callable(stage, seconds) after each stage.\n"
        "Returns a Field: u per input vertex, minima, maxima, saddles (input vertex arrays), morse_ok,\n"
        "constraints (dict), report (the dict of `hquad field --json`). Pass it to remesh(field=...).");
  m.def("auto_constraints", &auto_constraints_py, py::arg("V"), py::arg("F"), py::arg("auto_seed") = py::none(),
        py::arg("cluster_radius") = py::none(), py::kw_only(), py::arg("diameter") = false,
        py::arg("weld") = default_weld, py::arg("strict") = false, py::arg("progress") = py::none(),
        "auto_constraints(V, F, auto_seed=None, cluster_radius=None, *, diameter=False, weld, strict=False, progress=None) -> dict\n\n"
        "The automatic constraints (paper section 7.1, or the diameter ones) as the dict of the\n"
        "constraint file `hquad constraints` writes, in input vertex numbering: edit it and pass it to\n"
        "field() or remesh() as constraints.");
  m.def("remesh", &remesh_py, py::arg("V"), py::arg("F"), py::arg("constraints") = py::none(),
        py::arg("target_vertices") = defaults.target_vertices, py::arg("spacing") = py::none(),
        py::arg("alpha") = defaults.alpha, py::arg("tau") = defaults.tau, py::arg("weights") = default_weights,
        py::arg("features") = defaults.features, py::arg("feature_angle") = defaults.feature_angle_deg,
        py::arg("conforming") = defaults.conforming, py::arg("triangulate") = defaults.triangulate,
        py::arg("keep_t_junctions") = !defaults.join_t_junctions, py::arg("field") = py::none(),
        py::arg("progress") = py::none(), py::kw_only(), py::arg("auto_seed") = py::none(),
        py::arg("cluster_radius") = py::none(), py::arg("diameter") = false, py::arg("weld") = default_weld,
        py::arg("strict") = false, py::arg("symmetry") = "", py::arg("symmetry_plane") = py::none(),
        py::arg("symmetry_tolerance") = hquad::SymmetryOptions().tolerance, py::arg("quads_only") = defaults.quads_only,
        py::arg("quads_method") = "", py::arg("sizing") = py::none(), py::arg("sizing_scale") = 1.0,
        py::arg("max_deviation") = defaults.max_deviation, py::arg("max_vertices") = 0,
        "remesh(V, F, constraints=None, target_vertices=5000, spacing=None, alpha=1, tau=0.5,\n"
        "       weights='cotan', features=True, feature_angle=40, conforming=False, triangulate=False,\n"
        "       keep_t_junctions=False, field=None, progress=None, *, auto_seed=None,\n"
        "       cluster_radius=None, diameter=False, weld, strict=False, symmetry='',\n"
        "       symmetry_plane=None, symmetry_tolerance=0.001, quads_only=False, quads_method='',\n"
        "       sizing=None, sizing_scale=1, max_deviation=0, max_vertices=0) -> RemeshResult\n\n"
        "sizing: the wanted edge length per input vertex (numpy array), replacing the constant h;\n"
        "scaled to target_vertices, or used as given with target_vertices=None (times sizing_scale).\n"
        "max_deviation: bound on the two-sided distance, a fraction of the bounding-box diagonal,\n"
        "met by refining the spacing where the output strays (max_vertices: the budget, 0 = 10x).\n"
        "The quad-dominant remesh of `hquad remesh`, in memory. V: (n, 3) float32/float64; F: (m, 3)\n"
        "int32/int64 (or polygons, triangulated). Options as the CLI's: spacing h in model units, or\n"
        "target_vertices when spacing is None; alpha (curvature sensitivity), tau (stop distance),\n"
        "features and feature_angle (sharp edges kept), conforming (quads and triangles only),\n"
        "triangulate, keep_t_junctions, quads_only (every face a quad; not with triangulate) and quads_method ('split', the\n"
        "default, or 'pair', as --quads-method); symmetry ('x', 'x,y', ...) or symmetry_plane (nx, ny, nz, d) for a\n"
        "mirror-symmetric output as --symmetry / --symmetry-plane (report['symmetry'] has the input's mirror\n"
        "distance). constraints: dict or path as for field(); field: a Field or u\n"
        "per input vertex, used instead of solving. progress: callable(stage, seconds) after each stage.\n"
        "Returns a RemeshResult: V (k, 3) float64, faces (list of index arrays), face_offsets and\n"
        "face_indices (CSR), quads() / triangles() (m x 4 / m x 3 where every face allows), report\n"
        "(the dict of --report). The GIL is released while it works, so threads remesh in parallel.");
}
