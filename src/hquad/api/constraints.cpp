#include "hquad/api/constraints.h"

#include <cmath>
#include <sstream>

#include "hquad/errors.h"
#include "hquad/field/auto_constraints.h"
#include "hquad/field/resolve_constraints.h"
#include "hquad/io/constraint_file.h"
#include "hquad/io/read_mesh.h"

namespace hquad::api {
namespace {

struct Vec3Parse {
  bool ok = false;
  Vec3 value = Vec3::Zero();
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
Index auto_seed_vertex(const std::string& text, const PreparedMesh& pm) {
  if (text.find(',') != std::string::npos) {
    ConstraintSpec spec;
    PointConstraint p;
    const Vec3Parse v = parse_vec3(text);
    if (!v.ok) throw OptionError("--auto-seed: '" + text + "' is not a vertex index or x,y,z");
    p.position = v.value;
    spec.points.push_back(p);
    try {
      return resolve_constraints(spec, pm).vertices.at(0);
    } catch (const ConstraintError& e) {
      throw ConstraintError(std::string("--auto-seed: ") + e.what());
    }
  }
  std::size_t idx = 0;
  if (!parse_seed_index(text, idx)) throw OptionError("--auto-seed: '" + text + "' is not a vertex index or x,y,z");
  if (idx >= pm.input_to_mesh.size())
    throw ConstraintError("--auto-seed: vertex " + text + " does not exist (the input has " +
                          std::to_string(pm.input_to_mesh.size()) + " vertices, numbered from 0)");
  const Index v = pm.input_to_mesh[idx];
  if (v == kInvalid) throw ConstraintError("--auto-seed: vertex " + text + " belongs to no face");
  return v;
}

}  // namespace

bool parse_seed_index(const std::string& text, std::size_t& index) {
  std::size_t pos = 0;
  unsigned long long idx = 0;
  try {
    idx = std::stoull(text, &pos);
  } catch (const std::exception&) {
    return false;
  }
  if (pos != text.size() || text.empty() || text[0] == '-') return false;
  index = std::size_t(idx);
  return true;
}

const char* method_name(ConstraintMethod method) {
  switch (method) {
    case ConstraintMethod::File: return "file";
    case ConstraintMethod::Auto: return "auto";
    case ConstraintMethod::Diameter: return "diameter";
    case ConstraintMethod::FieldFile: return "field file";
    case ConstraintMethod::FieldValues: return "field values";
  }
  return "file";
}

void read_constraint_file(ConstraintRequest& request, const std::string& path) {
  if (path.empty()) return;
  try {
    request.spec = read_constraints(path);
  } catch (const IoError& e) {
    throw ConstraintError(e.what());  // the constraint file is an option: exit 3, not a bad input mesh
  }
  request.spec_name = path;
}

void parse_constraint_json(ConstraintRequest& request, std::string_view json_text, const std::string& name) {
  request.spec = parse_constraints(json_text, name);
  request.spec_name = name;
}

double field_cluster_radius(const PreparedMesh& mesh) { return 0.05 * mesh.mesh.bbox_diagonal(); }

ChosenConstraints choose_constraints(const ConstraintRequest& request, const LoadedMesh& mesh,
                                     double default_cluster_radius, const Progress& progress) {
  StageClock clock;
  const PreparedMesh& pm = mesh.prepared;
  ChosenConstraints c;
  if (!request.spec.empty()) {
    if (request.auto_mode || request.diameter)
      throw OptionError("give a constraint file or --auto / --diameter, not both");
    try {
      c.vertex = resolve_constraints(request.spec, pm);
    } catch (const ConstraintError& e) {
      if (request.spec_name.empty()) throw;
      throw ConstraintError(request.spec_name + ": " + e.what());  // say which file the item is in
    }
    c.method = ConstraintMethod::File;
  } else if (request.diameter) {
    if (request.auto_mode) throw OptionError("give --auto or --diameter, not both");
    c.vertex = diameter_constraints(pm.mesh);
    c.method = ConstraintMethod::Diameter;
    progress.report_note("diameter constraints: a minimum and a maximum at the ends of each component's diameter");
  } else {  // automatic, also the default without a spec (and for a spec `{}`)
    AutoConstraintOptions ao;
    if (!request.auto_seed.empty()) ao.seeds.push_back(auto_seed_vertex(request.auto_seed, pm));
    if (!(request.cluster_radius >= 0) || !std::isfinite(request.cluster_radius))
      throw OptionError("--cluster-radius must be a finite number >= 0");
    ao.cluster_radius = request.cluster_radius > 0 ? request.cluster_radius : default_cluster_radius;
    const AutoConstraints ac = auto_constraints(pm.mesh, ao);
    c.vertex = ac.constraints;
    c.method = ConstraintMethod::Auto;
    AutoConstraintSummary& s = c.automatic;
    for (Index v : ac.seeds) s.seeds.push_back(pm.mesh_to_input[v]);
    for (std::size_t k = ac.seeds.size(); k < ac.constraints.vertices.size(); ++k)
      s.maxima.emplace_back(pm.mesh_to_input[ac.constraints.vertices[k]], ac.constraints.values[k]);
    s.raw_maxima = ac.raw_maxima;
    s.cluster_radius = ao.cluster_radius;
    progress.report_note("automatic constraints: " + std::to_string(ac.seeds.size()) + " seed(s) as minima, " +
                         std::to_string(ac.maxima.size()) + " maxima kept of " + std::to_string(ac.raw_maxima) +
                         " Poisson-field maxima");
  }
  c.seconds = clock.lap();
  progress.report_stage("constraints", c.seconds,
                        std::to_string(c.vertex.vertices.size()) + " constrained vertices (" +
                            method_name(c.method) + ")");
  return c;
}

ConstraintSpec constraints_as_spec(const ChosenConstraints& chosen, const LoadedMesh& mesh) {
  ConstraintSpec spec;
  for (std::size_t k = 0; k < chosen.vertex.vertices.size(); ++k) {
    PointConstraint p;
    p.vertex = mesh.prepared.mesh_to_input[chosen.vertex.vertices[k]];
    p.value.number = chosen.vertex.values[k];
    if (chosen.vertex.values[k] == 0.0) p.value.kind = ConstraintValue::Kind::Min;
    spec.points.push_back(p);
  }
  return spec;
}

VertexData<double> read_field_for(const std::string& path, const PreparedMesh& pm) {
  std::vector<double> u;
  PolyMesh fm;
  try {
    fm = read_mesh(path, &u, "u");
  } catch (const Error& e) {
    throw OptionError(std::string("--field: ") + e.what());
  }
  const TriMesh& m = pm.mesh;
  auto mismatch = [&](const std::string& what) {
    throw OptionError("--field: " + path + " does not belong to this mesh: " + what +
                      " (write it with 'hquad field' from the same input and --weld)");
  };
  if (fm.num_vertices() != m.num_vertices())
    mismatch(std::to_string(fm.num_vertices()) + " vertices, the prepared mesh has " +
             std::to_string(m.num_vertices()));
  if (fm.num_faces() != m.num_faces())
    mismatch(std::to_string(fm.num_faces()) + " faces, the prepared mesh has " + std::to_string(m.num_faces()));
  const double tol = 1e-9 * m.bbox_diagonal();
  for (Index v = 0; v < m.num_vertices(); ++v)
    if ((fm.positions[v] - (m.position(v) + m.origin())).norm() > tol)
      mismatch("vertex " + std::to_string(v) + " is elsewhere");
  for (std::size_t f = 0; f < fm.num_faces(); ++f) {
    const Triangle& t = m.triangle(Index(f));
    if (fm.face_size(f) != 3 || fm.face(f)[0] != t[0] || fm.face(f)[1] != t[1] || fm.face(f)[2] != t[2])
      mismatch("face " + std::to_string(f) + " differs");
  }
  if (u.size() != m.num_vertices()) mismatch("it has no value 'u' per vertex");
  for (Index v = 0; v < m.num_vertices(); ++v)
    if (!std::isfinite(u[v])) throw OptionError("--field: " + path + ": u is not finite at vertex " + std::to_string(v));
  return u;
}

}  // namespace hquad::api
