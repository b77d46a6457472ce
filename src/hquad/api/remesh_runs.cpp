#include "hquad/api/remesh_runs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include <tbb/task_group.h>

#include "hquad/api/outputs.h"
#include "hquad/api/report.h"
#include "hquad/errors.h"
#include "hquad/io/read_mesh.h"
#include "hquad/io/read_sizing.h"
#include "hquad/io/staged_output.h"
#include "hquad/io/write_mesh.h"
#include "hquad/remesh_spacing.h"
#include "hquad/spacing/curvature.h"
#include "hquad/symmetry/mirror_and_weld.h"
#include "hquad/vertex_floor.h"

namespace hquad::api {
namespace {

std::string label_of(const RunValue& v) {
  if (!v.label.empty()) return v.label;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v.value);
  return buf;
}

void stage(StagedOutput& out, const std::string& path, std::string_view content) {
  try {
    out.add(path, content);
  } catch (const IoError& e) {
    throw OutputError(e.what());
  }
}

// The runs of the request's values, checked, with no paths filled in.
std::vector<PlannedRun> plan_values(const RemeshRequest& request) {
  std::vector<PlannedRun> runs;
  // Refused before the mesh is read (remesh() refuses it too).
  if (request.options.quads_only && request.options.triangulate)
    throw OptionError("--quads-only and --triangulate contradict each other (every face a quad, or every face a "
                      "triangle): give one of them");
  std::vector<RunValue> values = request.values;
  const bool by_spacing = request.vary == RunParameter::Spacing;
  const bool sizing = !request.sizing_file.empty() || !request.sizing_values.empty();
  // The sizing field is one value per input vertex; the symmetric remesh
  // works on a cut part with vertices of its own.
  if (sizing && request.symmetry.enabled())
    throw OptionError("--sizing cannot be combined with --symmetry yet (the field is for the whole input, the "
                      "symmetric remesh works on a cut part): give one of them");
  if (sizing && (by_spacing || request.options.spacing > 0))
    throw OptionError("--sizing gives the spacing; it cannot be combined with --spacing (scale it with --sizing-scale)");
  if (sizing && !request.sizing_file.empty() && !request.sizing_values.empty())
    throw OptionError("a sizing field given as values cannot be combined with a sizing file");
  if (sizing && (!(request.sizing_scale > 0) || !std::isfinite(request.sizing_scale)))
    throw OptionError("--sizing-scale must be a finite number > 0");
  // A sizing field used as given: one run, no target.
  if (sizing && values.empty() && request.options.target_vertices == 0) {
    PlannedRun r;
    r.label = "sizing";
    r.options = request.options;
    runs.push_back(std::move(r));
    return runs;
  }
  if (values.empty())
    values.push_back({by_spacing ? request.options.spacing : double(request.options.target_vertices), ""});
  for (const RunValue& v : values) {
    PlannedRun r;
    r.label = label_of(v);
    r.options = request.options;
    if (by_spacing) {
      if (!(v.value > 0) || !std::isfinite(v.value))
        throw OptionError("--spacing takes positive numbers, not '" + r.label + "'");
      r.options.spacing = v.value;
    } else {
      if (!(v.value >= 4 && v.value <= 100000000) || v.value != std::floor(v.value))
        throw OptionError("--target-vertices must be whole numbers between 4 and 100000000, not '" + r.label + "'");
      r.options.target_vertices = std::size_t(v.value);
    }
    runs.push_back(std::move(r));
  }
  return runs;
}

// A field file or given values leave constraints options nothing to do.
void check_field_source(const RemeshRequest& request) {
  const ConstraintRequest& c = request.constraints;
  const bool constraint_options =
      !c.spec_name.empty() || !c.spec.empty() || c.auto_mode || c.diameter || !c.auto_seed.empty();
  if (!request.field_file.empty() && constraint_options)
    throw OptionError("--field gives the field; constraints options cannot change it");
  if (!request.field_values.empty() && (constraint_options || !request.field_file.empty()))
    throw OptionError("a field given as values cannot be combined with constraints or a field file");
}


// The default cluster radius is 5 h, with h estimated from the area for a
// target count (the spacing the first run will start from).
// A sizing field used as given (`sizing`, per prepared vertex) gives its
// mean square density's spacing.
double h_estimate(const PreparedMesh& pm, const std::vector<PlannedRun>& plan, const VertexData<double>& sizing = {}) {
  const RemeshOptions& o0 = plan.front().options;
  double sizing_density = 0;
  for (double x : sizing) sizing_density += 1.0 / (x * x * double(sizing.size()));
  return o0.spacing > 0             ? o0.spacing
         : o0.target_vertices == 0 ? 1.0 / std::sqrt(sizing_density)
                                   : area_spacing(surface_area(pm.mesh), double(o0.target_vertices));
}

void warn_about(const RemeshResult& r, const RemeshOptions& o, std::size_t components, const Progress& progress) {
  const std::string floor = vertex_floor_warning(r, o, components);
  if (!floor.empty()) progress.report_note(floor);
  if (r.features_dropped)
    progress.report_note("warning: no valid mesh could be built along the feature chains; features were not kept");
  if (r.failed_components_kept)
    progress.report_note("warning: the flow-line net failed on " + std::to_string(r.failed_components_kept) +
                         " input components in every round; they are written as their input triangles");
  progress.report_note(remesh_summary(r));
}

// A run on the part, mirrored back. A net far coarser than the part's mesh
// can leave an edge across the part between two seam vertices, which no
// mirror can weld (four faces would share it); the part is then made again
// finer, at most 3 times, each at 1.25 times the target (0.9 times a given
// spacing). Where the plane grazes the surface a finer net can have such an
// edge too (octopus about y at 200 vertices: all four did), so the last one
// merges the two faces on it instead (not with --quads-only, whose faces
// must stay quads: there the error stays). `o` keeps the options that worked.
template <class Field>
RemeshResult mirrored_part_run(const SymmetricPart& part, const Field& u, RemeshOptions& o, const Progress& progress) {
  constexpr int kLastAttempt = 3;
  for (int attempt = 0;; ++attempt) {
    try {
      RemeshResult r = mirror_part_result(part, remesh_with_field(part.part.prepared, u, o), o.quads_only,
                                          attempt == kLastAttempt);
      if (attempt > 0 && attempt < kLastAttempt)
        progress.report_note("note: the part was remeshed " + std::to_string(attempt) +
                             " time(s) finer, so that the seam is clean (no edge across the part between two seam vertices, no "
                             "inner vertex on the plane)");
      if (attempt == kLastAttempt)
        progress.report_note("note: the part was remeshed " + std::to_string(attempt) +
                             " time(s) finer and still had an edge across it between two seam vertices; the two faces on "
                             "each such edge were merged into one");
      return r;
    } catch (const InnerSeamEdgeError&) {
      if (attempt == kLastAttempt) throw;
      if (o.spacing > 0)
        o.spacing *= 0.9;
      else
        o.target_vertices = std::size_t(std::ceil(1.25 * double(o.target_vertices)));
    }
  }
}

// A run for a better count than a first one that worked: a target scaled
// by the first's miss. When the part's net had to be refined far past its
// target (the octopus about y at 250 vertices made 3,700 on the half), the
// scaled target is a handful of vertices, whose spacing is refused as larger
// than the model; such a run, or one whose net fails, is no reason to give
// up the first: it is dropped (nullopt) with a note.
template <class Field>
std::optional<RemeshResult> count_run(const SymmetricPart& part, const Field& u, RemeshOptions& o,
                                      const Progress& progress) {
  auto dropped = [&](const std::exception& e) {
    progress.report_note("note: a run at " + std::to_string(o.target_vertices) +
                         " vertices on the part, for a count nearer the target, failed (" + e.what() +
                         "); the first run is kept");
  };
  try {
    return mirrored_part_run(part, u, o, progress);
  } catch (const OptionError& e) {
    dropped(e);
  } catch (const TopologyError& e) {
    dropped(e);
  } catch (const InnerSeamEdgeError& e) {
    dropped(e);
  }
  return std::nullopt;
}

// run_all with symmetry: the part on the kept side of the planes gets the
// constraints (automatic and diameter ones chosen on it, a file's moved onto it)
// and the field; each run remeshes it and mirrors it back.
template <class OnRun>
RemeshRunsResult run_symmetric(const LoadedMesh& mesh, const RemeshRequest& request,
                               const std::vector<PlannedRun>& plan, const Progress& progress,
                               const RemeshOptions& base, OnRun on_run) {
  if (!request.field_values.empty() || !request.field_file.empty())
    throw OptionError("--symmetry solves the field on the part it keeps, so it cannot take a given field (--field)");
  RemeshRunsResult out;
  out.symmetric = true;
  SymmetricPart part = cut_for_symmetry(mesh, request.symmetry, progress);
  out.symmetry = part.report;
  const PreparedMesh& pm = part.part.prepared;
  const double h = h_estimate(mesh.prepared, plan);
  const ConstraintRequest& cr = request.constraints;
  if (!cr.spec.empty()) {
    // A file names input vertices (or places) of the whole input.
    out.constraints = choose_constraints(cr, mesh, 5.0 * h, progress);
    out.constraints.vertex = constraints_on_part(part, mesh, out.constraints.vertex);
  } else {
    out.constraints = choose_constraints(request_on_part(part, mesh, cr), part.part, 5.0 * h, progress);
    out.constraints.automatic = summary_on_input(part, mesh, out.constraints.automatic);
  }
  out.field = solve_remesh_field(pm, out.constraints.vertex, base);
  for (const PlannedRun& run : plan) {
    RemeshOptions o = part_options(part, run.options);
    o.progress = progress.stage;
    o.cancelled = progress.cancelled;
    RemeshResult r = mirrored_part_run(part, out.field.u, o, progress);
    // The part hits its own count; the seam estimate can leave the whole
    // off. Once more for a part target scaled by the miss, the nearer kept.
    const double want = double(run.options.target_vertices);
    auto miss = [&](const RemeshResult& x) { return std::abs(double(x.mesh.num_vertices()) - want) / want; };
    // Where the count jumps with the target (the conforming step's strips
    // reaching the cut), a third run goes between two that bracket it.
    if (run.options.spacing == 0 && miss(r) > 0.08) {
      RemeshOptions o2 = o;
      const double n1 = double(r.mesh.num_vertices());
      o2.target_vertices = std::size_t(std::max(4.0, std::round(double(o.target_vertices) * want / n1)));
      std::optional<RemeshResult> again = count_run(part, out.field.u, o2, progress);
      if (again) {
        const double n2 = double(again->mesh.num_vertices());
        const bool bracket = (n1 - want) * (n2 - want) < 0 && n1 != n2;
        if (miss(*again) < miss(r)) r = std::move(*again);
        if (bracket && miss(r) > 0.08) {
          const double t1 = double(o.target_vertices), t2 = double(o2.target_vertices);
          RemeshOptions o3 = o;
          o3.target_vertices = std::size_t(std::max(4.0, std::round(t1 + (want - n1) * (t2 - t1) / (n2 - n1))));
          std::optional<RemeshResult> third = count_run(part, out.field.u, o3, progress);
          if (third && miss(*third) < miss(r)) r = std::move(*third);
        }
      }
    }
    if (r.check.boundary_loops != part.input_boundary_loops || r.check.euler_characteristic() != part.input_euler)
      progress.report_note("warning: the symmetric output has " + std::to_string(r.check.boundary_loops) +
                           " boundary loops and Euler characteristic " +
                           std::to_string(r.check.euler_characteristic()) + " where the input has " +
                           std::to_string(part.input_boundary_loops) + " and " + std::to_string(part.input_euler) +
                           ": the input's topology is not symmetric about the plane");
    // The floor is the whole input's, not the part's.
    r.vertex_floor = vertex_floor(mesh.prepared.mesh);
    RemeshRunRecord rec{run, std::move(r), 0};
    warn_about(rec.result, run.options, mesh.prepared.mesh.num_components(), progress);
    on_run(rec);
    out.runs.push_back(std::move(rec));
  }
  return out;
}

// The field every run uses (given, read or solved) and the constraints it
// was solved for, into `out`; `base.sizing` gets the request's sizing field.
void find_field(const LoadedMesh& mesh, const RemeshRequest& request, const std::vector<PlannedRun>& plan,
                const Progress& progress, RemeshOptions& base, RemeshRunsResult& out) {
  const PreparedMesh& pm = mesh.prepared;
  const VertexData<double> sizing = request_sizing(mesh, request);
  base.sizing = sizing;  // the options' checks in the field solve see it
  if (!sizing.empty())
    progress.report_stage("sizing", 0, request.sizing_file.empty() ? std::string("given") : "read from " + request.sizing_file);
  if (!request.field_values.empty()) {
    const std::size_t n = pm.mesh.num_vertices();
    if (request.field_values.size() != n)
      throw OptionError("the field has " + std::to_string(request.field_values.size()) +
                        " values but the prepared mesh has " + std::to_string(n) + " vertices");
    for (std::size_t v = 0; v < n; ++v)
      if (!std::isfinite(request.field_values[v]))
        throw OptionError("the field value of vertex " + std::to_string(v) + " is NaN or infinite");
    out.field.u = request.field_values;
    out.constraints.method = ConstraintMethod::FieldValues;
    progress.report_stage("field", 0, "given");
  } else if (!request.field_file.empty()) {
    StageClock clock;
    out.field.u = read_field_for(request.field_file, pm);
    out.field.seconds = clock.lap();
    progress.report_stage("field", out.field.seconds, "read from " + request.field_file);
    out.constraints.method = ConstraintMethod::FieldFile;
  } else {
    out.constraints = choose_constraints(request.constraints, mesh, 5.0 * h_estimate(pm, plan, sizing), progress);
    out.field = solve_remesh_field(pm, out.constraints.vertex, base);
  }
}

// Solves (or reads, or takes) the one field of every run, then computes the
// runs in order, handing each to `on_run` (which stages its file) before the
// next, so progress lines keep their order.
template <class OnRun>
RemeshRunsResult run_all(const LoadedMesh& mesh, const RemeshRequest& request, const std::vector<PlannedRun>& plan,
                         const Progress& progress, OnRun on_run) {
  HQUAD_ASSERT(!plan.empty(), "remesh_runs needs at least one planned run");
  RemeshRunsResult out;
  RemeshOptions base = request.options;
  base.progress = progress.stage;
  base.cancelled = progress.cancelled;
  if (request.symmetry.enabled()) return run_symmetric(mesh, request, plan, progress, base, on_run);
  const PreparedMesh& pm = mesh.prepared;
  // The curvature and the face repair's grid of input triangles depend on
  // the mesh alone: they are made on another core while the constraints and
  // the field are found, which do not need them.
  tbb::task_group beside;
  std::shared_ptr<const CurvatureField> curvature;
  std::shared_ptr<const InputTriangleGrid> input_grid;
  if (base.alpha > 0)
    beside.run([&] { curvature = std::make_shared<const CurvatureField>(estimate_curvature(pm.mesh)); });
  if (base.repair_faces) beside.run([&] { input_grid = make_input_triangle_grid(pm.mesh); });
  try {
    find_field(mesh, request, plan, progress, base, out);
  } catch (...) {
    // Not left running on a mesh the caller may free.
    try {
      beside.wait();
    } catch (...) {
    }
    throw;
  }
  beside.wait();
  for (const PlannedRun& run : plan) {
    RemeshOptions o = run.options;
    o.progress = progress.stage;
    o.cancelled = progress.cancelled;
    o.sizing = base.sizing;
    o.curvature = curvature;
    o.input_grid = input_grid;
    RemeshRunRecord rec{run, remesh_with_field(pm, out.field.u, o), 0};
    warn_about(rec.result, run.options, pm.mesh.num_components(), progress);
    on_run(rec);
    out.runs.push_back(std::move(rec));
  }
  return out;
}

}  // namespace

VertexData<double> request_sizing(const LoadedMesh& mesh, const RemeshRequest& request) {
  if (request.sizing_file.empty() && request.sizing_values.empty()) return {};
  if (!(request.sizing_scale > 0) || !std::isfinite(request.sizing_scale))
    throw OptionError("--sizing-scale must be a finite number > 0");
  std::vector<double> per_input = request.sizing_values;
  if (!request.sizing_file.empty()) {
    per_input = read_sizing(request.sizing_file, mesh.input);
  } else {
    if (per_input.size() != mesh.input.num_vertices())
      throw OptionError("the sizing field has " + std::to_string(per_input.size()) + " values but the mesh has " +
                        std::to_string(mesh.input.num_vertices()) + " vertices (one per input vertex)");
    for (std::size_t v = 0; v < per_input.size(); ++v)
      if (!std::isfinite(per_input[v]) || !(per_input[v] > 0))
        throw OptionError("the sizing value of input vertex " + std::to_string(v) + " is " +
                          std::to_string(per_input[v]) + ": every value must be a finite length > 0");
  }
  const PreparedMesh& pm = mesh.prepared;
  VertexData<double> out(pm.mesh.num_vertices());
  for (Index v = 0; v < pm.mesh.num_vertices(); ++v) out[v] = request.sizing_scale * per_input[pm.mesh_to_input[v]];
  return out;
}

RemeshOptions::QuadsMethod parse_quads_method(const std::string& name, bool quads_only) {
  if (name.empty()) return RemeshOptions::QuadsMethod::SplitEveryFace;
  if (!quads_only) throw OptionError("--quads-method " + name + " applies to --quads-only output: add --quads-only");
  if (name == "split") return RemeshOptions::QuadsMethod::SplitEveryFace;
  if (name == "pair") return RemeshOptions::QuadsMethod::PairTriangles;
  throw OptionError("--quads-method must be split or pair, not '" + name + "'");
}

const char* quads_method_name(RemeshOptions::QuadsMethod method) {
  return method == RemeshOptions::QuadsMethod::PairTriangles ? "pair" : "split";
}

std::vector<PlannedRun> plan_runs(const RemeshRequest& request) {
  std::vector<PlannedRun> runs = plan_values(request);
  if (runs.size() > 1 && request.output.find("{}") == std::string::npos)
    throw OptionError("several values of --spacing/--target-vertices need a {} in OUT for the value");
  const bool report_per_run = runs.size() == 1 || request.report.find("{}") != std::string::npos;
  for (PlannedRun& r : runs) {
    r.output = fill_placeholder(request.output, r.label);
    check_mesh_output_path(r.output);
    if (!request.report.empty()) {
      const std::string report = fill_placeholder(request.report, r.label);
      check_output_path(report);
      if (report_per_run) r.report = report;
    }
  }
  check_field_source(request);
  check_symmetry_options(request.symmetry);
  return runs;
}

std::vector<PlannedRun> plan_memory_runs(const RemeshRequest& request) {
  if (!request.output.empty() || !request.report.empty())
    throw OptionError("runs kept in memory write no files; leave the output and report paths empty");
  std::vector<PlannedRun> runs = plan_values(request);
  check_field_source(request);
  check_symmetry_options(request.symmetry);
  return runs;
}

RemeshRunsResult remesh_runs(const LoadedMesh& mesh, const RemeshRequest& request,
                             const std::vector<PlannedRun>& plan, const Progress& progress) {
  StagedOutput files;
  RemeshRunsResult out = run_all(mesh, request, plan, progress, [&](RemeshRunRecord& rec) {
    StageClock clock;
    stage(files, rec.run.output, write_mesh_to_string(rec.result.mesh, format_from_path(rec.run.output)));
    rec.write_seconds = clock.lap();
    progress.report_stage("write", rec.write_seconds, rec.run.output);
  });
  if (!request.report.empty()) {
    for (std::size_t k = 0; k < out.runs.size(); ++k)
      if (!out.runs[k].run.report.empty())
        stage(files, out.runs[k].run.report, remesh_report(mesh, request, out, k).dump(2) + "\n");
    if (out.runs.size() > 1 && request.report.find("{}") == std::string::npos)
      stage(files, request.report, remesh_reports(mesh, request, out).dump(2) + "\n");
  }
  try {
    files.commit();
  } catch (const IoError& e) {
    throw OutputError(e.what());
  }
  return out;
}

RemeshRunsResult compute_runs(const LoadedMesh& mesh, const RemeshRequest& request,
                              const std::vector<PlannedRun>& plan, const Progress& progress) {
  return run_all(mesh, request, plan, progress, [](RemeshRunRecord&) {});
}

}  // namespace hquad::api
