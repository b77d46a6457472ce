#include "hquad/api/report.h"

#include <algorithm>
#include <cstdio>

#include "hquad/postprocess/valence_stats.h"

namespace hquad::api {
namespace {

// One row per reported count: JSON key, member, and the phrase of the
// progress line's summary (nullptr: not summarised). Rows are in summary
// order; JSON objects sort their keys anyway.
struct RepairRow {
  const char* key;
  Index RepairReport::*count;
  const char* phrase;
};
const RepairRow kRepairRows[] = {
    {"welded", &RepairReport::welded, "vertices welded"},
    {"degenerate_faces", &RepairReport::degenerate_faces, "degenerate faces removed"},
    {"edge_splits", &RepairReport::edge_splits, "edges split to close zero-area gaps"},
    {"unreferenced", &RepairReport::unreferenced, "unreferenced vertices dropped"},
    {"flipped", &RepairReport::flipped, "faces flipped"},
    {"non_manifold_edges_split", &RepairReport::non_manifold_edges_split, "non-manifold edges cut"},
    {"split_vertices", &RepairReport::split_vertices, "pinched vertices split"},
    {"triangulated_polygons", &RepairReport::triangulated_polygons, "polygons triangulated"},
};

// The conforming step's object (postprocess/conforming.h).
struct ConformRow {
  const char* key;
  Json (*value)(const ConformStats&);
};
const ConformRow kConformRows[] = {
    {"merged_groups", [](const ConformStats& c) { return Json(c.merged_groups); }},
    {"split_polygons", [](const ConformStats& c) { return Json(c.split_polygons); }},
    {"added_vertices", [](const ConformStats& c) { return Json(c.added_vertices); }},
    {"triangles", [](const ConformStats& c) { return Json(c.triangles_out); }},
    {"quads", [](const ConformStats& c) { return Json(c.quads_out); }},
    {"quad_fraction", [](const ConformStats& c) { return Json(c.quad_fraction()); }},
    {"fallback_faces", [](const ConformStats& c) { return Json(c.fallback_faces); }},
};

// The face repair's object: "before" counts are of the extraction, "after"
// of the output written (postprocess/repair_faces.h).
struct FaceRepairRow {
  const char* key;
  Json (*value)(const RepairFacesStats&);
};
const FaceRepairRow kFaceRepairRows[] = {
    {"splits", [](const RepairFacesStats& r) { return Json(r.splits); }},
    {"collapses", [](const RepairFacesStats& r) { return Json(r.collapses); }},
    {"relocations", [](const RepairFacesStats& r) { return Json(r.relocations); }},
    {"inverted_before", [](const RepairFacesStats& r) { return Json(r.before.inverted.size()); }},
    {"degenerate_before", [](const RepairFacesStats& r) { return Json(r.before.degenerate.size()); }},
    {"inverted_after", [](const RepairFacesStats& r) { return Json(r.after.inverted.size()); }},
    {"degenerate_after", [](const RepairFacesStats& r) { return Json(r.after.degenerate.size()); }},
    {"work", [](const RepairFacesStats& r) { return Json(r.work); }},
    {"work_budget", [](const RepairFacesStats& r) { return Json(r.work_budget); }},
    {"budget_spent", [](const RepairFacesStats& r) { return Json(r.budget_spent); }},
};

Json faces_by_size_report(const MeshCheck& c) {
  Json j = Json::object();
  for (std::size_t k = 0; k < c.faces_by_size.size(); ++k)
    if (c.faces_by_size[k]) j[std::to_string(k)] = c.faces_by_size[k];
  return j;
}

Json features_report(const RemeshResult& r) {
  return {{"chains", r.feature_chains},
          {"corners", r.feature_corners},
          {"edges", r.feature_edges},
          {"output_feature_vertices", r.extraction.feature_nodes},
          {"dropped", r.features_dropped},
          {"snapped_vertices", r.chain_simplify.snaps},
          {"slid_chain_nodes", r.chain_simplify.slides},
          {"faces_removed", r.chain_simplify.faces_removed},
          {"quads_gained", r.chain_simplify.quads_gained}};
}

// Interior vertices, irregular ones (valence other than 4) and the valence
// histogram, counted as the evaluator counts them (postprocess/valence_stats.h).
void add_valence_report(Json& j, const ValenceStats& s) {
  Json hist = Json::object();
  for (const auto& [valence, count] : s.histogram) hist[std::to_string(valence)] = count;
  j["interior_vertices"] = s.interior_vertices;
  j["irregular_vertices"] = s.irregular_vertices;
  j["valence_histogram"] = hist;
}

Json path_or_null(const std::string& path) { return path.empty() ? Json(nullptr) : Json(path); }

void add_constraint_method(Json& j, const ChosenConstraints& c) {
  j["constraint_method"] = method_name(c.method);
  if (c.method == ConstraintMethod::Auto) j["auto_constraints"] = auto_constraints_report(c.automatic);
}

}  // namespace

std::string repairs_summary(const RepairReport& r) {
  std::string s;
  for (const RepairRow& row : kRepairRows) {
    const Index n = r.*row.count;
    if (n == 0 || !row.phrase) continue;
    s += (s.empty() ? "" : ", ") + std::to_string(n) + " " + row.phrase;
  }
  return s.empty() ? "no repairs needed" : s;
}

std::string remesh_summary(const RemeshResult& r) {
  const ValenceStats v = valence_stats(r.mesh);
  std::size_t quads = 0;
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f) quads += r.mesh.face_size(f) == 4;
  const double pct = r.mesh.num_faces() ? 100.0 * double(quads) / double(r.mesh.num_faces()) : 0.0;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f%%", pct);
  return "output: " + std::to_string(r.mesh.num_vertices()) + " vertices, " + std::to_string(r.mesh.num_faces()) +
         " faces (" + buf + " quads), " + std::to_string(v.irregular_vertices) + " irregular of " +
         std::to_string(v.interior_vertices) + " interior vertices" +
         (r.minimal_parts ? ", " + std::to_string(r.minimal_parts) + " small parts as minimal meshes" : std::string()) +
         (r.own_spacing_parts ? ", " + std::to_string(r.own_spacing_parts) + " parts with a spacing of their own"
                              : std::string());
}

bool below_vertex_floor(const RemeshResult& r, const RemeshOptions& o) {
  return !(o.spacing > 0) && o.target_vertices > 0 && o.target_vertices < r.vertex_floor;
}

std::string vertex_floor_warning(const RemeshResult& r, const RemeshOptions& o, std::size_t components) {
  if (!below_vertex_floor(r, o)) return {};
  return "warning: the target of " + std::to_string(o.target_vertices) + " vertices is below " +
         std::to_string(r.vertex_floor) + ", the fewest the input's " + std::to_string(components) +
         " components can be written with (each at least its smallest valid mesh: 4 vertices for a closed part, "
         "more for handles and rims); the output has " + std::to_string(r.mesh.num_vertices()) +
         " (give a target of at least " + std::to_string(r.vertex_floor) + ", or remove small parts)";
}

Json repairs_report(const RepairReport& r) {
  Json j = Json::object();
  for (const RepairRow& row : kRepairRows) j[row.key] = r.*row.count;
  return j;
}

Json mesh_report(const LoadedMesh& l) {
  const TriMesh& m = l.prepared.mesh;
  long chi = 0, genus = 0;
  Json comps = Json::array();
  for (const auto& c : m.components()) {
    chi += c.euler_characteristic;
    genus += c.genus;
    comps.push_back({{"vertices", c.vertices},
                     {"faces", c.faces},
                     {"edges", c.edges},
                     {"boundary_loops", c.boundary_loops},
                     {"euler_characteristic", c.euler_characteristic},
                     {"genus", c.genus}});
  }
  double area = 0;
  for (Index f = 0; f < m.num_faces(); ++f) area += m.face_area(f);
  // The structure of the mesh as read (a quad mesh before its triangulation).
  Json structure = Json::object();
  add_valence_report(structure, valence_stats(l.input));
  return {{"file", l.source},
          {"input_structure", structure},
          {"input_vertices", l.input.num_vertices()},
          {"input_faces", l.input.num_faces()},
          {"vertices", m.num_vertices()},
          {"faces", m.num_faces()},
          {"edges", m.num_edges()},
          {"components", m.num_components()},
          {"boundary_loops", m.boundary_loops().size()},
          {"euler_characteristic", chi},
          {"genus", genus},
          {"surface_area", area},
          {"bbox_diagonal", m.bbox_diagonal()},
          {"repairs", repairs_report(l.prepared.repairs)},
          {"per_component", comps}};
}

Json auto_constraints_report(const AutoConstraintSummary& s) {
  Json seeds = Json::array(), maxima = Json::array();
  for (Index v : s.seeds) seeds.push_back(v);
  for (const auto& [v, value] : s.maxima) maxima.push_back({{"vertex", v}, {"value", value}});
  return {{"seeds", seeds}, {"maxima", maxima}, {"raw_maxima", s.raw_maxima}, {"cluster_radius", s.cluster_radius}};
}

Json field_report(const LoadedMesh& mesh, const ChosenConstraints& constraints, const FieldOptions& options,
                  const FieldResult& field, const std::string& output) {
  Json j = mesh_report(mesh);
  j["weights"] = weights_name(options.weights);
  if (options.mean_value_fallback) {
    j["weights_used"] = weights_name(field.weights_used);
    j["spurious_cotan_extrema"] = field.spurious_extrema;
  }
  j["constrained_vertices"] = constraints.vertex.vertices.size();
  add_constraint_method(j, constraints);
  const CriticalCounts& t = field.critical.total;
  j["minima"] = t.minima;
  j["maxima"] = t.maxima;
  j["saddles"] = t.saddles;
  j["boundary_minima"] = t.boundary_minima;
  j["boundary_maxima"] = t.boundary_maxima;
  j["boundary_saddles"] = t.boundary_saddles;
  j["morse_ok"] = field.critical.morse_ok;
  j["solve_seconds"] = field.solve_seconds;
  if (!output.empty()) j["output"] = output;
  return j;
}

Json constraints_report(const std::string& output, const ChosenConstraints& constraints, std::size_t points) {
  Json j = {{"output", output}, {"points", points}};
  add_constraint_method(j, constraints);
  return j;
}

Json symmetry_report(const SymmetryReport& s) {
  Json planes = Json::array();
  double worst = 0;
  for (const SymmetryPlaneReport& p : s.planes) {
    const double d = p.input_distance.max_distance;
    worst = std::max(worst, d);
    // n . p = d with the normal pointing to the side kept (an axis plane
    // stores its coordinate as offset and the side apart).
    const double d_plane = p.plane.axis >= 0 ? p.plane.side * p.plane.offset : p.plane.offset;
    planes.push_back({{"plane", {p.plane.normal.x(), p.plane.normal.y(), p.plane.normal.z(), d_plane}},
                      {"axis", p.plane.axis >= 0 ? Json(std::string(1, "xyz"[p.plane.axis])) : Json(nullptr)},
                      {"max_mirror_distance", d},
                      {"max_mirror_distance_relative", s.diagonal > 0 ? d / s.diagonal : 0.0},
                      {"mean_mirror_distance", p.input_distance.mean_distance},
                      {"cut_vertices", p.new_vertices},
                      {"snapped_vertices", p.snapped_vertices}});
  }
  return {{"planes", planes},
          {"max_mirror_distance", worst},
          {"max_mirror_distance_relative", s.diagonal > 0 ? worst / s.diagonal : 0.0},
          {"tolerance", s.tolerance},
          {"input_symmetric", s.input_symmetric}};
}

Json remesh_report(const LoadedMesh& mesh, const RemeshRequest& request, const RemeshRunsResult& result,
                   std::size_t k) {
  const RemeshRunRecord& rec = result.runs.at(k);
  const RemeshResult& r = rec.result;
  const RemeshOptions& o = rec.run.options;
  const bool by_spacing = request.vary == RunParameter::Spacing;
  // Every stage of the process, reading to writing, so they add up to the
  // run (the constraints are chosen once for every run of a list).
  Json stages = Json::object();
  stages["read"] = mesh.read_seconds;
  stages["prepare"] = mesh.prepare_seconds;
  if (result.symmetric) stages["symmetry"] = result.symmetry.seconds;
  stages["constraints"] = result.constraints.seconds;
  stages["field"] = result.field.seconds;
  for (const auto& [name, sec] : r.stage_seconds) stages[name] = sec;
  stages["write"] = rec.write_seconds;
  Json rep = {{"input", mesh.source},
              {"output", path_or_null(rec.run.output)},
              {"options",
               {{"spacing", by_spacing ? Json(o.spacing) : Json(nullptr)},
                {"target_vertices", by_spacing || o.target_vertices == 0 ? Json(nullptr) : Json(o.target_vertices)},
                {"alpha", o.alpha},
                {"tau", o.tau},
                {"features", o.features},
                {"feature_angle", o.feature_angle_deg},
                {"conforming", o.conforming},
                {"triangulate", o.triangulate},
                {"quads_only", o.quads_only},
                {"keep_t_junctions", !o.join_t_junctions},
                {"weights", weights_name(o.weights)},
                {"weld", request.weld},
                {"constraints", path_or_null(request.constraints.spec_name)},
                {"field", path_or_null(request.field_file)}}},
              {"stages", stages},
              {"vertices", r.mesh.num_vertices()},
              {"faces", r.mesh.num_faces()},
              {"faces_by_size", faces_by_size_report(r.check)},
              {"minima", r.critical.minima},
              {"maxima", r.critical.maxima},
              {"saddles", r.critical.saddles},
              {"spacing", r.spacing},
              {"euler_characteristic", r.check.euler_characteristic()},
              {"closed", r.check.closed()},
              {"manifold", r.check.manifold()},
              {"boundary_loops", r.check.boundary_loops},
              {"t_junctions", count_t_junctions(r.mesh)},
              {"straight_vertices", std::count(r.straight_vertices.begin(), r.straight_vertices.end(), 1)},
              {"joined_t_junctions", r.joined_t_junctions},
              {"fold_refinements", r.fold_refinements},
              {"boundary_refinements", r.boundary_refinements},
              {"valence_two_dissolved", r.valence_two_dissolved},
              {"input_components_kept", r.input_components_kept},
              {"minimal_parts", r.minimal_parts},
              {"own_spacing_parts", r.own_spacing_parts},
              {"vertex_floor", r.vertex_floor},
              {"below_vertex_floor", below_vertex_floor(r, result.runs[k].run.options)},
              {"input_subdivisions", r.input_subdivisions},
              {"features", features_report(r)},
              {"gradient_lines", r.gradient_lines},
              {"isolines", r.isolines},
              {"attempts", r.attempts},
              {"weights_used", weights_name(result.field.weights_used)},
              {"spurious_cotan_extrema", result.field.spurious_extrema},
              {"repairs", repairs_report(mesh.prepared.repairs)}};
  add_constraint_method(rep, result.constraints);
  if (result.symmetric) rep["symmetry"] = symmetry_report(result.symmetry);
  add_valence_report(rep, valence_stats(r.mesh));
  if (o.quads_only)
    rep["quads_only"] = {{"edge_vertices", r.quads_split.edge_vertices},
                         {"curve_vertices", r.quads_split.curve_vertices},
                         {"centre_vertices", r.quads_split.centre_vertices},
                         {"centres_moved", r.quads_split.centres_moved},
                         {"triangle_pairs", r.quads_split.triangle_pairs},
                         {"faces_split", r.quads_split.faces_split}};
  if (o.quads_only)
    rep["options"]["quads_method"] = quads_method_name(o.quads_method);
  if (o.quads_only && o.quads_method == RemeshOptions::QuadsMethod::PairTriangles)
    rep["quads_only"]["pairing"] = {{"triangles", r.quads_pairing.triangles},
                                    {"strips", r.quads_pairing.strips},
                                    {"strip_quads", r.quads_pairing.strip_quads},
                                    {"merged_ends", r.quads_pairing.merged_ends},
                                    {"straight_corners", r.quads_pairing.straight_corners},
                                    {"centre_splits", r.quads_pairing.centre_splits}};
  // Only with a bound, so reports without one keep their keys.
  if (o.max_deviation > 0) {
    rep["options"]["max_deviation"] = o.max_deviation;
    rep["max_deviation"] = {{"input_to_output", r.deviation_input_to_output},
                            {"output_to_input", r.deviation_output_to_input},
                            {"rounds", r.deviation_rounds}};
  }
  // Only with a sizing field, so reports without one keep their keys.
  if (!request.sizing_file.empty() || !request.sizing_values.empty()) {
    rep["options"]["sizing"] = request.sizing_file.empty() ? Json("given") : Json(request.sizing_file);
    rep["options"]["sizing_scale"] = request.sizing_scale;
  }
  Json repair = Json::object();
  for (const FaceRepairRow& row : kFaceRepairRows) repair[row.key] = row.value(r.repair);
  rep["repair"] = repair;
  if (o.conforming) {
    Json c = Json::object();
    for (const ConformRow& row : kConformRows) c[row.key] = row.value(r.conform);
    rep["conforming"] = c;
  }
  return rep;
}

Json remesh_reports(const LoadedMesh& mesh, const RemeshRequest& request, const RemeshRunsResult& result) {
  if (result.runs.size() == 1) return remesh_report(mesh, request, result, 0);
  Json all = Json::array();
  for (std::size_t k = 0; k < result.runs.size(); ++k) all.push_back(remesh_report(mesh, request, result, k));
  return {{"runs", all}};
}

}  // namespace hquad::api
