#include "hquad/api/field.h"

#include <algorithm>
#include <limits>

#include "hquad/errors.h"
#include "hquad/io/read_mesh.h"
#include "hquad/io/write_mesh.h"
#include "hquad/remesh.h"

namespace hquad::api {

const char* weights_name(LaplacianWeights weights) {
  return weights == LaplacianWeights::Cotan ? "cotan" : "mean-value";
}

LaplacianWeights parse_weights(const std::string& w) {
  if (w == "cotan") return LaplacianWeights::Cotan;
  if (w == "mean-value") return LaplacianWeights::MeanValue;
  throw OptionError("--weights must be cotan or mean-value, not '" + w + "'");
}

FieldResult compute_field(const LoadedMesh& mesh, const ChosenConstraints& constraints, const FieldOptions& options,
                          const Progress& progress) {
  const TriMesh& m = mesh.prepared.mesh;
  FieldResult r;
  StageClock clock;
  if (options.mean_value_fallback) {
    // The same solve remesh makes, so a field shown here is the field remesh traces.
    RemeshOptions ro;
    ro.weights = options.weights;
    ro.mean_value_fallback = true;
    RemeshField rf = solve_remesh_field(mesh.prepared, constraints.vertex, ro);
    r.u = std::move(rf.u);
    r.weights_used = rf.weights_used;
    r.spurious_extrema = rf.spurious_extrema;
  } else {
    HarmonicOptions ho;
    ho.weights = options.weights;
    r.u = solve_harmonic(m, constraints.vertex, ho);
    r.weights_used = options.weights;
  }
  r.solve_seconds = clock.lap();
  progress.report_stage("solve", r.solve_seconds, std::string(weights_name(r.weights_used)) + " weights");
  if (options.gradient) {
    r.gradient = compute_gradient(m, r.u);
    progress.report_stage("gradient", clock.lap());
  }
  r.critical = classify_critical_points(m, r.u);
  const CriticalCounts& t = r.critical.total;
  progress.report_stage("classify", clock.lap(),
                        std::to_string(t.minima) + " minima, " + std::to_string(t.maxima) + " maxima, " +
                            std::to_string(t.saddles) + " saddles" +
                            (r.critical.morse_ok ? "" : " (Morse check FAILED)"));
  return r;
}

std::vector<double> field_on_input(const LoadedMesh& mesh, const VertexData<double>& u) {
  const std::vector<Index>& to_mesh = mesh.prepared.input_to_mesh;
  HQUAD_ASSERT(u.size() == mesh.prepared.mesh.num_vertices(), "field_on_input: one value per prepared vertex");
  std::vector<double> out(to_mesh.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t v = 0; v < to_mesh.size(); ++v)
    if (to_mesh[v] != kInvalid) out[v] = u[to_mesh[v]];
  return out;
}

VertexData<double> field_from_input(const LoadedMesh& mesh, const std::vector<double>& input_values) {
  const std::size_t n = mesh.input.num_vertices();
  if (input_values.size() != n)
    throw OptionError("the field has " + std::to_string(input_values.size()) + " values but the mesh has " +
                      std::to_string(n) + " vertices");
  const std::vector<Index>& to_input = mesh.prepared.mesh_to_input;
  VertexData<double> u(to_input.size());
  for (std::size_t v = 0; v < to_input.size(); ++v) u[v] = input_values[to_input[v]];
  return u;
}

std::vector<Index> critical_input_vertices(const LoadedMesh& mesh, const CriticalPoints& critical, CriticalKind kind) {
  std::vector<Index> out;
  for (const CriticalSet& s : critical.sets)
    if (s.kind == kind)
      for (Index v : s.vertices) out.push_back(mesh.prepared.mesh_to_input[v]);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string field_file_contents(const std::string& path, const LoadedMesh& mesh, const VertexData<double>& u) {
  const MeshFormat format = format_from_path(path);
  if (format == MeshFormat::Stl)
    throw InputError("'" + path + "': writing STL is not supported (it cannot hold polygons); use .obj, .off, .ply, .gltf or .glb");
  WriteOptions wo;
  wo.vertex_scalar = &u;
  wo.scalar_name = "u";
  return write_mesh_to_string(to_poly_mesh(mesh.prepared.mesh), format, wo);
}

}  // namespace hquad::api

namespace hquad::api {

std::string sizing_file_contents(const std::string& path, const LoadedMesh& mesh, const VertexData<double>& h) {
  bool ply = false;
  try {
    ply = format_from_path(path) == MeshFormat::Ply;
  } catch (const InputError&) {
    // An unknown extension: not a PLY either.
  }
  if (!ply)
    throw OptionError("--sizing-out: '" + path + "' must be a .ply file (the mesh with vertex property h)");
  const PreparedMesh& pm = mesh.prepared;
  HQUAD_ASSERT(h.size() == pm.mesh.num_vertices(), "sizing_file_contents: one value per prepared vertex");
  double mean = 0;
  for (double x : h) mean += x / double(h.size());
  std::vector<double> per_input(mesh.input.num_vertices(), mean);
  for (std::size_t v = 0; v < per_input.size() && v < pm.input_to_mesh.size(); ++v)
    if (pm.input_to_mesh[v] != kInvalid) per_input[v] = h[pm.input_to_mesh[v]];
  WriteOptions wo;
  wo.vertex_scalar = &per_input;
  wo.scalar_name = "h";
  return write_mesh_to_string(mesh.input, MeshFormat::Ply, wo);
}

}  // namespace hquad::api
