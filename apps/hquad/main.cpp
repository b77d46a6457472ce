// The hquad command line: parses options, calls the library, prints
// progress and reports, writes files, and maps errors to exit codes.
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <memory>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <unistd.h>
#include <iostream>
#include <nlohmann/json.hpp>
#include <cmath>
#include <sstream>
#include <string>

#include "hquad/errors.h"
#include "hquad/field/auto_constraints.h"
#include "hquad/field/critical_points.h"
#include "hquad/field/gradient.h"
#include "hquad/field/harmonic.h"
#include "hquad/field/resolve_constraints.h"
#include "hquad/io/constraint_file.h"
#include "hquad/io/read_mesh.h"
#include "hquad/io/write_mesh.h"
#include "hquad/mesh/prepare.h"
#include "hquad/remesh.h"
#include "hquad/version.h"

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

enum ExitCode { kOk = 0, kUsage = 1, kBadInput = 2, kBadOptions = 3, kInternal = 4 };

const char* kExitCodes =
    "Exit codes: 0 success; 1 usage error; 2 bad input file (unreadable, malformed, non-manifold);\n"
    "3 bad constraints or options (including an unwritable output path); 4 internal failure.";

// An output file could not be written: the user's path is at fault, not the input.
struct OutputFailure : hquad::Error {
  using hquad::Error::Error;
};

class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet) {}
  void start() { t0_ = Clock::now(); }
  double stage(const std::string& name, const std::string& detail = "") {
    const double s = std::chrono::duration<double>(Clock::now() - t0_).count();
    if (!quiet_) {
      std::fprintf(stderr, "hquad: %-10s %8.3f s%s%s\n", name.c_str(), s, detail.empty() ? "" : "  ",
                   detail.c_str());
    }
    t0_ = Clock::now();
    return s;
  }
  void note(const std::string& text) const {
    if (!quiet_) std::fprintf(stderr, "hquad: %s\n", text.c_str());
  }

 private:
  bool quiet_;
  Clock::time_point t0_ = Clock::now();
};

struct CommonArgs {
  std::string input;
  double weld = 1e-7;
  bool json = false;
  bool quiet = false;
};

json repairs_json(const hquad::RepairReport& r) {
  return {{"welded", r.welded},
          {"degenerate_faces", r.degenerate_faces},
          {"unreferenced", r.unreferenced},
          {"flipped", r.flipped},
          {"split_vertices", r.split_vertices},
          {"triangulated_polygons", r.triangulated_polygons},
          {"edge_splits", r.edge_splits}};
}

std::string repairs_text(const hquad::RepairReport& r) {
  std::string s;
  auto add = [&](hquad::Index n, const char* what) {
    if (n == 0) return;
    s += (s.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  };
  add(r.welded, "vertices welded");
  add(r.degenerate_faces, "degenerate faces removed");
  add(r.edge_splits, "edges split to close zero-area gaps");
  add(r.unreferenced, "unreferenced vertices dropped");
  add(r.flipped, "faces flipped");
  add(r.split_vertices, "pinched vertices split");
  add(r.triangulated_polygons, "polygons triangulated");
  return s.empty() ? "no repairs needed" : s;
}

json mesh_json(const std::string& path, const hquad::PolyMesh& input, const hquad::PreparedMesh& pm) {
  const hquad::TriMesh& m = pm.mesh;
  long chi = 0, genus = 0;
  json comps = json::array();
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
  for (hquad::Index f = 0; f < m.num_faces(); ++f) area += m.face_area(f);
  return {{"file", path},
          {"input_vertices", input.num_vertices()},
          {"input_faces", input.num_faces()},
          {"vertices", m.num_vertices()},
          {"faces", m.num_faces()},
          {"edges", m.num_edges()},
          {"components", m.num_components()},
          {"boundary_loops", m.boundary_loops().size()},
          {"euler_characteristic", chi},
          {"genus", genus},
          {"surface_area", area},
          {"bbox_diagonal", m.bbox_diagonal()},
          {"repairs", repairs_json(pm.repairs)},
          {"per_component", comps}};
}

struct Loaded {
  hquad::PolyMesh input;
  hquad::PreparedMesh prepared;
};

Loaded load(const CommonArgs& a, Progress& progress) {
  Loaded l;
  progress.start();
  l.input = hquad::read_mesh(a.input);
  progress.stage("read", std::to_string(l.input.num_vertices()) + " vertices, " +
                             std::to_string(l.input.num_faces()) + " faces");
  hquad::PrepareOptions po;
  po.weld_tolerance = a.weld;
  l.prepared = hquad::prepare_mesh(l.input, po);
  progress.stage("prepare", repairs_text(l.prepared.repairs));
  return l;
}

// Fails before any work when the output could not be written anyway.
void check_output_path(const std::string& path) {
  if (path.empty()) return;
  const std::filesystem::path p(path);
  const std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw OutputFailure("cannot write '" + path + "': the folder '" + dir.string() + "' does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throw OutputFailure("cannot write '" + path + "': the folder '" + dir.string() + "' is not writable");
  if (std::filesystem::is_directory(p, ec)) throw OutputFailure("cannot write '" + path + "': it is a folder");
}

void write_output(const std::string& path, const hquad::PolyMesh& mesh, const hquad::WriteOptions& o) {
  try {
    hquad::write_mesh(path, mesh, o);
  } catch (const hquad::IoError& e) {
    throw OutputFailure(e.what());
  } catch (const hquad::InputError& e) {  // unsupported output extension
    throw OutputFailure(e.what());
  }
}

int run_info(const CommonArgs& a) {
  Progress progress(a.quiet || a.json);
  const Loaded l = load(a, progress);
  const json j = mesh_json(a.input, l.input, l.prepared);
  if (a.json) {
    std::cout << j.dump(2) << "\n";
    return kOk;
  }
  std::cout << "file:                 " << a.input << "\n"
            << "input:                " << l.input.num_vertices() << " vertices, " << l.input.num_faces()
            << " faces\n"
            << "prepared:             " << j["vertices"] << " vertices, " << j["faces"] << " triangles, "
            << j["edges"] << " edges\n"
            << "components:           " << j["components"] << "\n"
            << "boundary loops:       " << j["boundary_loops"] << "\n"
            << "Euler characteristic: " << j["euler_characteristic"] << "\n"
            << "genus:                " << j["genus"] << "\n"
            << "bbox diagonal:        " << j["bbox_diagonal"] << "\n"
            << "repairs:              " << repairs_text(l.prepared.repairs) << "\n";
  int k = 0;
  for (const auto& c : j["per_component"])
    std::cout << "  component " << k++ << ": " << c["vertices"] << " vertices, " << c["faces"]
              << " faces, chi " << c["euler_characteristic"] << ", genus " << c["genus"] << ", "
              << c["boundary_loops"] << " boundary loops\n";
  return kOk;
}

// How constraints are chosen when no constraint file is given.
struct AutoArgs {
  bool auto_mode = false;      // --auto
  bool diameter = false;       // --diameter
  std::string seed;            // --auto-seed VERTEX or x,y,z
  double cluster_radius = 0;   // --cluster-radius R (model units; 0 = default)
};

struct FieldArgs {
  CommonArgs common;
  std::string constraints;
  std::string output;
  std::string weights = "cotan";
  AutoArgs autoc;
};

hquad::LaplacianWeights parse_weights(const std::string& w) {
  if (w == "cotan") return hquad::LaplacianWeights::Cotan;
  if (w == "mean-value") return hquad::LaplacianWeights::MeanValue;
  throw hquad::OptionError("--weights must be cotan or mean-value, not '" + w + "'");
}

hquad::ConstraintSpec read_spec(const std::string& path) {
  if (path.empty()) return {};
  try {
    return hquad::read_constraints(path);
  } catch (const hquad::IoError& e) {
    throw hquad::ConstraintError(e.what());  // the constraint file is an option: exit 3
  }
}

struct Vec3Parse {
  bool ok = false;
  hquad::Vec3 value = hquad::Vec3::Zero();
};

Vec3Parse parse_vec3(const std::string& text) {
  Vec3Parse r;
  std::stringstream ss(text);
  std::string part;
  int k = 0;
  while (std::getline(ss, part, ',')) {
    if (k >= 3) return r;
    try {
      std::size_t pos = 0;
      r.value[k] = std::stod(part, &pos);
      if (pos != part.size() || !std::isfinite(r.value[k])) return r;
    } catch (const std::exception&) {
      return r;
    }
    ++k;
  }
  r.ok = k == 3;
  return r;
}

// The mesh vertex named by --auto-seed: an input vertex index or x,y,z.
hquad::Index auto_seed_vertex(const std::string& text, const hquad::PreparedMesh& pm) {
  if (text.find(',') != std::string::npos) {
    hquad::ConstraintSpec spec;
    hquad::PointConstraint p;
    Vec3Parse v = parse_vec3(text);
    if (!v.ok) throw hquad::OptionError("--auto-seed: '" + text + "' is not a vertex index or x,y,z");
    p.position = v.value;
    spec.points.push_back(p);
    try {
      return hquad::resolve_constraints(spec, pm).vertices.at(0);
    } catch (const hquad::ConstraintError& e) {
      throw hquad::ConstraintError(std::string("--auto-seed: ") + e.what());
    }
  }
  std::size_t pos = 0;
  unsigned long long idx = 0;
  try {
    idx = std::stoull(text, &pos);
  } catch (const std::exception&) {
    pos = 0;
  }
  if (pos != text.size() || text.empty() || text[0] == '-')
    throw hquad::OptionError("--auto-seed: '" + text + "' is not a vertex index or x,y,z");
  if (idx >= pm.input_to_mesh.size())
    throw hquad::ConstraintError("--auto-seed: vertex " + text + " does not exist (the input has " +
                                 std::to_string(pm.input_to_mesh.size()) + " vertices, numbered from 0)");
  const hquad::Index v = pm.input_to_mesh[idx];
  if (v == hquad::kInvalid)
    throw hquad::ConstraintError("--auto-seed: vertex " + text + " belongs to no face");
  return v;
}

struct ChosenConstraints {
  hquad::VertexConstraints vertex;
  std::string method;  // "file", "auto" or "diameter"
  json report = json::object();
};

ChosenConstraints constraints_for(const hquad::ConstraintSpec& spec, const std::string& file,
                                  const hquad::PreparedMesh& pm, const AutoArgs& a, double default_cluster_radius,
                                  Progress& progress) {
  ChosenConstraints c;
  if (!spec.empty()) {
    if (a.auto_mode || a.diameter) throw hquad::OptionError("give a constraint file or --auto / --diameter, not both");
    try {
      c.vertex = hquad::resolve_constraints(spec, pm);
    } catch (const hquad::ConstraintError& e) {
      throw hquad::ConstraintError(file + ": " + e.what());  // say which file the item is in
    }
    c.method = "file";
  } else if (a.diameter) {
    if (a.auto_mode) throw hquad::OptionError("give --auto or --diameter, not both");
    c.vertex = hquad::diameter_constraints(pm.mesh);
    c.method = "diameter";
    progress.note("diameter constraints: a minimum and a maximum at the ends of each component's diameter");
  } else {  // --auto, also the default without a constraint file
    hquad::AutoConstraintOptions ao;
    if (!a.seed.empty()) ao.seeds.push_back(auto_seed_vertex(a.seed, pm));
    if (!(a.cluster_radius >= 0) || !std::isfinite(a.cluster_radius))
      throw hquad::OptionError("--cluster-radius must be a finite number >= 0");
    ao.cluster_radius = a.cluster_radius > 0 ? a.cluster_radius : default_cluster_radius;
    const hquad::AutoConstraints ac = hquad::auto_constraints(pm.mesh, ao);
    c.vertex = ac.constraints;
    c.method = "auto";
    json seeds = json::array(), maxima = json::array();
    for (hquad::Index v : ac.seeds) seeds.push_back(pm.mesh_to_input[v]);
    for (std::size_t k = ac.seeds.size(); k < ac.constraints.vertices.size(); ++k)
      maxima.push_back({{"vertex", pm.mesh_to_input[ac.constraints.vertices[k]]}, {"value", ac.constraints.values[k]}});
    c.report = {{"seeds", seeds}, {"maxima", maxima}, {"raw_maxima", ac.raw_maxima},
                {"cluster_radius", ao.cluster_radius}};
    progress.note("automatic constraints: " + std::to_string(ac.seeds.size()) + " seed(s) as minima, " +
                  std::to_string(ac.maxima.size()) + " maxima kept of " + std::to_string(ac.raw_maxima) +
                  " Poisson-field maxima");
  }
  progress.stage("constraints", std::to_string(c.vertex.vertices.size()) + " constrained vertices (" + c.method + ")");
  return c;
}

int run_field(const FieldArgs& a) {
  Progress progress(a.common.quiet || a.common.json);
  hquad::HarmonicOptions ho;
  ho.weights = parse_weights(a.weights);
  // Read the constraints before the mesh so a typo there fails fast.
  const hquad::ConstraintSpec spec = read_spec(a.constraints);
  check_output_path(a.output);
  const Loaded l = load(a.common, progress);
  const hquad::TriMesh& mesh = l.prepared.mesh;
  const ChosenConstraints chosen =
      constraints_for(spec, a.constraints, l.prepared, a.autoc, 0.05 * l.prepared.mesh.bbox_diagonal(), progress);
  const hquad::VertexConstraints& vc = chosen.vertex;
  const auto t_solve = Clock::now();
  const hquad::VertexData<double> u = hquad::solve_harmonic(mesh, vc, ho);
  const double solve_seconds = std::chrono::duration<double>(Clock::now() - t_solve).count();
  progress.stage("solve", a.weights + " weights");
  const hquad::CriticalPoints cp = hquad::classify_critical_points(mesh, u);
  progress.stage("classify", std::to_string(cp.total.minima) + " minima, " + std::to_string(cp.total.maxima) +
                                 " maxima, " + std::to_string(cp.total.saddles) + " saddles" +
                                 (cp.morse_ok ? "" : " (Morse check FAILED)"));
  if (!a.output.empty()) {
    hquad::WriteOptions wo;
    wo.vertex_scalar = &u;
    wo.scalar_name = "u";
    write_output(a.output, hquad::to_poly_mesh(mesh), wo);
    progress.stage("write", a.output);
  }
  if (a.common.json) {
    json j = mesh_json(a.common.input, l.input, l.prepared);
    j["weights"] = a.weights;
    j["constrained_vertices"] = vc.vertices.size();
    j["constraint_method"] = chosen.method;
    if (chosen.method == "auto") j["auto_constraints"] = chosen.report;
    j["minima"] = cp.total.minima;
    j["maxima"] = cp.total.maxima;
    j["saddles"] = cp.total.saddles;
    j["boundary_minima"] = cp.total.boundary_minima;
    j["boundary_maxima"] = cp.total.boundary_maxima;
    j["boundary_saddles"] = cp.total.boundary_saddles;
    j["morse_ok"] = cp.morse_ok;
    j["solve_seconds"] = solve_seconds;
    if (!a.output.empty()) j["output"] = a.output;
    std::cout << j.dump(2) << "\n";
  }
  return kOk;
}

struct RemeshArgs {
  AutoArgs autoc;
  CommonArgs common;
  std::string output;
  std::string constraints;
  std::string weights = "cotan";
  std::string report;
  std::string field;
  std::string spacing;                  // one value or a comma-separated list
  std::string target_vertices = "5000";  // likewise
  double alpha = 1;
  double tau = 0.5;
  double feature_angle = 40;
  bool no_features = false;
  bool conforming = false;
  bool triangulate = false;
  bool keep_t_junctions = false;
};

json faces_by_size_json(const hquad::MeshCheck& c) {
  json j = json::object();
  for (std::size_t k = 0; k < c.faces_by_size.size(); ++k)
    if (c.faces_by_size[k]) j[std::to_string(k)] = c.faces_by_size[k];
  return j;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) out.push_back(part);
  if (!text.empty() && text.back() == ',') out.push_back("");
  return out;
}

double parse_positive(const std::string& text, const char* option) {
  try {
    std::size_t pos = 0;
    const double x = std::stod(text, &pos);
    if (pos == text.size() && x > 0 && std::isfinite(x)) return x;
  } catch (const std::exception&) {
  }
  throw hquad::OptionError(std::string(option) + " takes positive numbers, not '" + text + "'");
}

std::string replace_placeholder(const std::string& path, const std::string& value) {
  std::string out = path;
  const auto pos = out.find("{}");
  if (pos != std::string::npos) out.replace(pos, 2, value);
  return out;
}

// A field file written by `hquad field` for this very mesh: same prepared
// vertices (to 1e-9 of the diagonal) and faces, and a finite 'u' per vertex.
hquad::VertexData<double> read_field_for(const std::string& path, const hquad::PreparedMesh& pm) {
  std::vector<double> u;
  hquad::PolyMesh fm;
  try {
    fm = hquad::read_mesh(path, &u, "u");
  } catch (const hquad::Error& e) {
    throw hquad::OptionError(std::string("--field: ") + e.what());
  }
  const hquad::TriMesh& m = pm.mesh;
  auto mismatch = [&](const std::string& what) {
    throw hquad::OptionError("--field: " + path + " does not belong to this mesh: " + what +
                             " (write it with 'hquad field' from the same input and --weld)");
  };
  if (fm.num_vertices() != m.num_vertices())
    mismatch(std::to_string(fm.num_vertices()) + " vertices, the prepared mesh has " +
             std::to_string(m.num_vertices()));
  if (fm.num_faces() != m.num_faces())
    mismatch(std::to_string(fm.num_faces()) + " faces, the prepared mesh has " + std::to_string(m.num_faces()));
  const double tol = 1e-9 * m.bbox_diagonal();
  for (hquad::Index v = 0; v < m.num_vertices(); ++v)
    if ((fm.positions[v] - (m.position(v) + m.origin())).norm() > tol)
      mismatch("vertex " + std::to_string(v) + " is elsewhere");
  for (std::size_t f = 0; f < fm.num_faces(); ++f) {
    const hquad::Triangle& t = m.triangle(hquad::Index(f));
    if (fm.face_size(f) != 3 || fm.face(f)[0] != t[0] || fm.face(f)[1] != t[1] || fm.face(f)[2] != t[2])
      mismatch("face " + std::to_string(f) + " differs");
  }
  if (u.size() != m.num_vertices()) mismatch("it has no value 'u' per vertex");
  for (hquad::Index v = 0; v < m.num_vertices(); ++v)
    if (!std::isfinite(u[v])) throw hquad::OptionError("--field: " + path + ": u is not finite at vertex " + std::to_string(v));
  return u;
}

int run_remesh(const RemeshArgs& a, bool spacing_given, bool target_given) {
  Progress progress(a.common.quiet);
  if (spacing_given && target_given) throw hquad::OptionError("give --spacing or --target-vertices, not both");
  hquad::RemeshOptions base;
  base.weights = parse_weights(a.weights);
  base.alpha = a.alpha;
  base.tau = a.tau;
  base.features = !a.no_features;
  base.feature_angle_deg = a.feature_angle;
  base.conforming = a.conforming;
  base.triangulate = a.triangulate;
  base.join_t_junctions = !a.keep_t_junctions;
  base.progress = [&](const std::string& stage, double seconds, const std::string& detail) {
    (void)seconds;
    progress.stage(stage, detail);
  };
  // One run per listed spacing or target: the field is solved once for all.
  struct Run {
    std::string label;
    hquad::RemeshOptions options;
  };
  std::vector<Run> runs;
  const std::vector<std::string> values = split_list(spacing_given ? a.spacing : a.target_vertices);
  for (const std::string& v : values) {
    Run r{v, base};
    if (spacing_given) {
      r.options.spacing = parse_positive(v, "--spacing");
    } else {
      const double n = parse_positive(v, "--target-vertices");
      if (n != std::floor(n) || n < 4 || n > 100000000)
        throw hquad::OptionError("--target-vertices must be whole numbers between 4 and 100000000, not '" + v + "'");
      r.options.target_vertices = std::size_t(n);
    }
    runs.push_back(r);
  }
  if (runs.size() > 1 && a.output.find("{}") == std::string::npos)
    throw hquad::OptionError("several values of --spacing/--target-vertices need a {} in OUT for the value");
  for (const Run& r : runs) {
    const std::string out = replace_placeholder(a.output, r.label);
    try {
      hquad::format_from_path(out);  // an unsupported output extension fails before any work
    } catch (const hquad::InputError& e) {
      throw OutputFailure(e.what());
    }
    check_output_path(out);
    check_output_path(replace_placeholder(a.report, r.label));
  }
  if (!a.field.empty() && (!a.constraints.empty() || a.autoc.auto_mode || a.autoc.diameter || !a.autoc.seed.empty()))
    throw hquad::OptionError("--field gives the field; constraints options cannot change it");
  const hquad::ConstraintSpec spec = read_spec(a.constraints);
  const Loaded l = load(a.common, progress);

  hquad::RemeshField field;
  ChosenConstraints chosen;
  if (!a.field.empty()) {
    progress.start();
    field.u = read_field_for(a.field, l.prepared);
    field.seconds = progress.stage("field", "read from " + a.field);
    chosen.method = "field file";
  } else {
    double area = 0;
    for (hquad::Index f = 0; f < l.prepared.mesh.num_faces(); ++f) area += l.prepared.mesh.face_area(f);
    const hquad::RemeshOptions& o0 = runs.front().options;
    const double h_estimate = o0.spacing > 0 ? o0.spacing : std::sqrt(1.08 * area / double(o0.target_vertices));
    chosen = constraints_for(spec, a.constraints, l.prepared, a.autoc, 5.0 * h_estimate, progress);
    progress.start();
    field = hquad::solve_remesh_field(l.prepared, chosen.vertex, base);
  }

  json all = json::array();
  for (const Run& run : runs) {
    const std::string out = replace_placeholder(a.output, run.label);
    progress.start();
    hquad::RemeshResult r = hquad::remesh_with_field(l.prepared, field.u, run.options);
    progress.start();
    if (r.features_dropped)
      progress.note("warning: no valid mesh could be built along the feature chains; features were not kept");
    write_output(out, r.mesh, {});
    const double write_s = progress.stage("write", out);
    json stages = json::object();
    stages["field"] = field.seconds;
    for (const auto& [name, sec] : r.stage_seconds) stages[name] = sec;
    stages["write"] = write_s;
    json rep = {{"input", a.common.input},
                {"output", out},
                {"options",
                 {{"spacing", spacing_given ? json(run.options.spacing) : json(nullptr)},
                  {"target_vertices", spacing_given ? json(nullptr) : json(run.options.target_vertices)},
                  {"alpha", a.alpha},
                  {"tau", a.tau},
                  {"features", !a.no_features},
                  {"feature_angle", a.feature_angle},
                  {"conforming", a.conforming},
                  {"triangulate", a.triangulate},
                  {"keep_t_junctions", a.keep_t_junctions},
                  {"weights", a.weights},
                  {"weld", a.common.weld},
                  {"constraints", a.constraints.empty() ? json(nullptr) : json(a.constraints)},
                  {"field", a.field.empty() ? json(nullptr) : json(a.field)}}},
                {"stages", stages},
                {"vertices", r.mesh.num_vertices()},
                {"faces", r.mesh.num_faces()},
                {"faces_by_size", faces_by_size_json(r.check)},
                {"minima", r.critical.minima},
                {"maxima", r.critical.maxima},
                {"saddles", r.critical.saddles},
                {"spacing", r.spacing},
                {"euler_characteristic", r.check.euler_characteristic()},
                {"closed", r.check.closed()},
                {"manifold", r.check.manifold()},
                {"boundary_loops", r.check.boundary_loops},
                {"t_junctions", hquad::count_t_junctions(r.mesh)},
                {"straight_vertices", std::count(r.straight_vertices.begin(), r.straight_vertices.end(), 1)},
                {"joined_t_junctions", r.joined_t_junctions},
                {"fold_refinements", r.fold_refinements},
                {"features",
                 {{"chains", r.feature_chains},
                  {"corners", r.feature_corners},
                  {"edges", r.feature_edges},
                  {"output_feature_vertices", r.extraction.feature_nodes},
                  {"dropped", r.features_dropped},
                  {"snapped_vertices", r.chain_simplify.snaps},
                  {"slid_chain_nodes", r.chain_simplify.slides},
                  {"faces_removed", r.chain_simplify.faces_removed},
                  {"quads_gained", r.chain_simplify.quads_gained}}},
                {"gradient_lines", r.gradient_lines},
                {"isolines", r.isolines},
                {"attempts", r.attempts},
                {"weights_used", field.weights_used == hquad::LaplacianWeights::Cotan ? "cotan" : "mean-value"},
                {"spurious_cotan_extrema", field.spurious_extrema},
                {"constraint_method", chosen.method},
                {"repairs", repairs_json(l.prepared.repairs)}};
    if (chosen.method == "auto") rep["auto_constraints"] = chosen.report;
    // Face repair (extract/repair_faces.h): "before" counts are of the
    // extraction, "after" of the output written.
    rep["repair"] = {{"splits", r.repair.splits},
                     {"collapses", r.repair.collapses},
                     {"relocations", r.repair.relocations},
                     {"inverted_before", r.repair.before.inverted.size()},
                     {"degenerate_before", r.repair.before.degenerate.size()},
                     {"inverted_after", r.repair.after.inverted.size()},
                     {"degenerate_after", r.repair.after.degenerate.size()}};
    if (a.conforming)
      rep["conforming"] = {{"merged_groups", r.conform.merged_groups},
                           {"split_polygons", r.conform.split_polygons},
                           {"added_vertices", r.conform.added_vertices},
                           {"triangles", r.conform.triangles_out},
                           {"quads", r.conform.quads_out},
                           {"quad_fraction", r.conform.quad_fraction()},
                           {"fallback_faces", r.conform.fallback_faces}};
    if (!a.report.empty() && (runs.size() == 1 || a.report.find("{}") != std::string::npos)) {
      try {
        hquad::write_file_atomically(replace_placeholder(a.report, run.label), rep.dump(2) + "\n");
      } catch (const hquad::IoError& e) {
        throw OutputFailure(e.what());
      }
    }
    if (a.common.json && runs.size() == 1) std::cout << rep.dump(2) << "\n";
    all.push_back(std::move(rep));
  }
  if (runs.size() > 1) {
    const json combined = {{"runs", all}};
    if (!a.report.empty() && a.report.find("{}") == std::string::npos) {
      try {
        hquad::write_file_atomically(a.report, combined.dump(2) + "\n");
      } catch (const hquad::IoError& e) {
        throw OutputFailure(e.what());
      }
    }
    if (a.common.json) std::cout << combined.dump(2) << "\n";
  }
  return kOk;
}

struct ConstraintsArgs {
  CommonArgs common;
  AutoArgs autoc;
  std::string output;
};

// Writes the automatic constraints as an editable constraint file (input vertex ids).
int run_constraints(const ConstraintsArgs& a) {
  Progress progress(a.common.quiet || a.common.json);
  check_output_path(a.output);
  const Loaded l = load(a.common, progress);
  const ChosenConstraints chosen =
      constraints_for({}, "", l.prepared, a.autoc, 0.05 * l.prepared.mesh.bbox_diagonal(), progress);
  hquad::ConstraintSpec spec;
  for (std::size_t k = 0; k < chosen.vertex.vertices.size(); ++k) {
    hquad::PointConstraint p;
    p.vertex = l.prepared.mesh_to_input[chosen.vertex.vertices[k]];
    p.value.number = chosen.vertex.values[k];
    if (chosen.vertex.values[k] == 0.0) p.value.kind = hquad::ConstraintValue::Kind::Min;
    spec.points.push_back(p);
  }
  try {
    hquad::write_file_atomically(a.output, hquad::constraints_to_json(spec));
  } catch (const hquad::IoError& e) {
    throw OutputFailure(e.what());
  }
  progress.stage("write", a.output);
  if (a.common.json) {
    json j = {{"output", a.output}, {"constraint_method", chosen.method}, {"points", spec.points.size()}};
    if (chosen.method == "auto") j["auto_constraints"] = chosen.report;
    std::cout << j.dump(2) << "\n";
  }
  return kOk;
}

void add_auto(CLI::App* cmd, AutoArgs& a) {
  cmd->add_flag("--auto", a.auto_mode,
                "Automatic constraints (paper 7.1; the default without -c): maxima of a Poisson field, "
                "clustered, and a seed as minimum");
  cmd->add_flag("--diameter", a.diameter, "A minimum and a maximum at the ends of each component's diameter");
  cmd->add_option("--auto-seed", a.seed, "Seed of the Poisson field: an input vertex index (0-based) or x,y,z");
  cmd->add_option("--cluster-radius", a.cluster_radius,
                  "Maxima closer than this (model units) merge (default 5 h for remesh, 5% of the diagonal for field)");
}

void add_common(CLI::App* cmd, CommonArgs& a) {
  cmd->add_option("input", a.input, "Input mesh (.obj, .off, .ply, .stl)")->required();
  cmd->add_option("--weld", a.weld,
                  "Merge vertices closer than this fraction of the bounding-box diagonal (0 = off)")
      ->capture_default_str();
  cmd->add_flag("--json", a.json, "Print one JSON object on stdout instead of text");
  cmd->add_flag("-q,--quiet", a.quiet, "No progress output on stderr");
}

// The app-wide --threads option (results do not depend on it: parallel loops
// write to fixed slots).


}  // namespace

int main(int argc, char** argv) {
  CLI::App app{std::string("hquad ") + hquad::version() +
               " - quad-dominant remeshing of triangle meshes with harmonic fields"};
  app.footer(kExitCodes);
  app.set_version_flag("--version", std::string("hquad ") + hquad::version());
  int threads = 0;
  app.add_option("--threads", threads, "Worker threads (default: all cores); the output does not depend on it")
      ->check(CLI::Range(0, 1024));
  app.require_subcommand(1);

  CommonArgs info_args;
  CLI::App* info = app.add_subcommand("info", "Read and prepare a mesh; report its topology and repairs");
  add_common(info, info_args);

  FieldArgs field_args;
  CLI::App* field = app.add_subcommand("field", "Solve the harmonic field under constraints and write it");
  add_common(field, field_args.common);
  field->add_option("-c,--constraints", field_args.constraints,
                    "Constraint file (JSON; see README). Without it: automatic constraints (--auto)");
  field->add_option("-o,--output", field_args.output, "Output mesh with the field as vertex property 'u' (.ply)");
  field->add_option("--weights", field_args.weights, "Laplacian weights: cotan or mean-value")
      ->capture_default_str();
  add_auto(field, field_args.autoc);

  ConstraintsArgs constraints_args;
  CLI::App* cons = app.add_subcommand("constraints", "Write the automatic constraints as an editable constraint file");
  add_common(cons, constraints_args.common);
  cons->add_option("-o,--output", constraints_args.output, "Constraint file to write (JSON)")->required();
  add_auto(cons, constraints_args.autoc);

  RemeshArgs remesh_args;
  CLI::App* rem = app.add_subcommand("remesh", "Remesh IN into a quad-dominant mesh OUT (.obj, .off, .ply)");
  add_common(rem, remesh_args.common);
  rem->add_option("output", remesh_args.output, "Output mesh (.obj, .off or .ply)")->required();
  rem->add_option("-c,--constraints", remesh_args.constraints,
                  "Constraint file (JSON; see README). Without it: automatic constraints (--auto)");
  CLI::Option* spacing_opt = rem->add_option(
      "--spacing", remesh_args.spacing,
      "Isotropic spacing h in model units; a list H1,H2,... writes one output per value ({} in OUT)");
  CLI::Option* target_opt =
      rem->add_option("--target-vertices", remesh_args.target_vertices,
                      "Choose h so the output has about N vertices (default 5000); a list N1,N2,... as for --spacing");
  rem->add_option("--field", remesh_args.field,
                  "Use the field written by 'hquad field' for this mesh instead of solving it again");
  rem->add_option("--alpha", remesh_args.alpha, "Curvature sensitivity of the spacing (paper eq. 13); 0 = isotropic")
      ->capture_default_str();
  rem->add_option("--tau", remesh_args.tau, "Lines stop closer than tau*h to a line of their family")
      ->capture_default_str();
  rem->add_option("--weights", remesh_args.weights, "Laplacian weights: cotan or mean-value")->capture_default_str();
  rem->add_option("--feature-angle", remesh_args.feature_angle,
                  "Input edges with a dihedral angle above DEG degrees are sharp features, kept as output edges")
      ->capture_default_str();
  rem->add_flag("--no-features", remesh_args.no_features, "Do not keep sharp features");
  rem->add_flag("--conforming", remesh_args.conforming,
                "Conforming output of quads and triangles only: T-junctions resolved, larger polygons cut");
  rem->add_flag("--keep-t-junctions", remesh_args.keep_t_junctions,
                "Keep every stopped flow line as it stops (the paper's output); by default stopped lines that meet "
                "end to end across a few quads are carried on to each other");
  rem->add_flag("--triangulate", remesh_args.triangulate,
                "All-triangle output: each quad split along its shorter diagonal (after --conforming if given)");
  rem->add_option("--report", remesh_args.report, "Write a JSON report (options, stage times, counts)");
  add_auto(rem, remesh_args.autoc);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "hquad: error: " << e.what() << "\nRun 'hquad --help' for usage.\n";
    return kUsage;
  }

  // Limits TBB's parallelism for the whole run when --threads is given.
  std::unique_ptr<tbb::global_control> thread_limit;
  if (threads > 0)
    thread_limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  try {
    if (*info) return run_info(info_args);
    if (*field) return run_field(field_args);
    if (*cons) return run_constraints(constraints_args);
    if (*rem) return run_remesh(remesh_args, spacing_opt->count() > 0, target_opt->count() > 0);
  } catch (const hquad::InputError& e) {
    std::cerr << "hquad: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const hquad::TopologyError& e) {
    std::cerr << "hquad: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const hquad::IoError& e) {
    std::cerr << "hquad: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const hquad::ConstraintError& e) {
    std::cerr << "hquad: error: " << e.what() << "\n";
    return kBadOptions;
  } catch (const hquad::OptionError& e) {
    std::cerr << "hquad: error: " << e.what() << "\n";
    return kBadOptions;
  } catch (const OutputFailure& e) {
    std::cerr << "hquad: error: " << e.what() << "\n";
    return kBadOptions;
  } catch (const hquad::Error& e) {
    std::cerr << "hquad: internal error: " << e.what() << "\n";
    return kInternal;
  } catch (const std::bad_alloc&) {
    std::cerr << "hquad: internal error: out of memory\n";
    return kInternal;
  } catch (const std::exception& e) {
    std::cerr << "hquad: internal error: " << e.what() << "\n";
    return kInternal;
  }
  return kUsage;
}
