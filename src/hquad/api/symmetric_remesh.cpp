#include "hquad/api/symmetric_remesh.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "hquad/errors.h"
#include "hquad/postprocess/check_mesh.h"
#include "hquad/remesh_spacing.h"
#include "hquad/symmetry/cut_by_plane.h"
#include "hquad/symmetry/mend_seam_corners.h"
#include "hquad/symmetry/merge_across_seam_edges.h"
#include "hquad/symmetry/mirror_and_weld.h"

namespace hquad::api {
namespace {

PolyMesh model_triangles(const TriMesh& m) {
  PolyMesh p;
  p.positions.reserve(m.num_vertices());
  for (Index v = 0; v < m.num_vertices(); ++v) p.positions.push_back(m.position(v) + m.origin());
  for (Index f = 0; f < m.num_faces(); ++f) p.add_face({m.triangle(f)[0], m.triangle(f)[1], m.triangle(f)[2]});
  return p;
}

Index nearest_vertex(const TriMesh& m, const Vec3& model_point) {
  const Vec3 q = model_point - m.origin();
  Index best = kInvalid;
  double best_d = std::numeric_limits<double>::infinity();
  for (Index v = 0; v < m.num_vertices(); ++v) {
    const double d = (m.position(v) - q).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = v;
    }
  }
  return best;
}

// A point carried onto the kept side of every plane (mirrored where it is
// on the other side), so it lands on the part.
Vec3 onto_kept_side(const std::vector<SymmetryPlaneReport>& planes, Vec3 p) {
  for (const SymmetryPlaneReport& r : planes)
    if (r.plane.signed_distance(p) < 0) p = r.plane.mirror(p);
  return p;
}

// The planes each output vertex lies on, from its place on the part: a
// vertex or an edge of the part's boundary whose ends lie on the plane.
// `inner` gets those of the vertices on a cut that are inside the output.
std::vector<std::uint8_t> output_on_planes(const SymmetricPart& part, const RemeshResult& r,
                                           std::vector<std::uint8_t>& inner) {
  const PreparedMesh& pm = part.part.prepared;
  const TriMesh& m = pm.mesh;
  auto flags_of = [&](Index v) { return part.on_planes[pm.mesh_to_input[v]]; };
  std::vector<std::uint8_t> out(r.mesh.num_vertices(), 0);
  inner.assign(out.size(), 0);
  HQUAD_ASSERT(r.vertex_points.size() == r.mesh.num_vertices(), "symmetric remesh: one surface point per vertex");
  auto at_vertex = [&](Index w) -> std::uint8_t { return m.is_boundary_vertex(w) ? flags_of(w) : 0; };
  auto on_edge = [&](Index h, double t) -> std::uint8_t {
    if (t == 0) return at_vertex(m.from(h));
    if (t == 1) return at_vertex(m.to(h));
    // Edge points sit on the canonical halfedge, the boundary one here.
    return m.is_boundary_halfedge(h) ? std::uint8_t(flags_of(m.from(h)) & flags_of(m.to(h))) : 0;
  };
  for (std::size_t v = 0; v < out.size(); ++v) {
    const SurfacePoint& sp = r.vertex_points[v];
    if (sp.kind == SurfacePoint::Kind::Vertex) {
      out[v] = at_vertex(sp.element);
    } else if (sp.kind == SurfacePoint::Kind::Edge) {
      out[v] = on_edge(sp.element, sp.t);
    } else {
      // A face point the post-processes placed on a side of its face (a zero
      // barycentric coordinate) lies on that side's edge or corner.
      for (int i = 0; i < 3; ++i) {
        if (sp.bary[i] != 0) continue;
        const Index h = 3 * sp.element + Index((i + 1) % 3);  // the side opposite corner i
        const double w = sp.bary[(i + 2) % 3];
        out[v] |= on_edge(h, w);
      }
    }
  }
  // A vertex on the output's boundary whose point is not exactly on the
  // part's boundary (a post-process placed it by a closest-point query, a
  // rounding or a fraction of a cell inside a face) still ends a seam edge:
  // it takes the flags of the nearest boundary side of its face (then
  // mirror_and_weld moves it onto the plane).
  std::vector<char> on_boundary(out.size(), 0);
  {
    std::map<std::pair<Index, Index>, int> uses;
    for (std::size_t f = 0; f < r.mesh.num_faces(); ++f) {
      const Index* c = r.mesh.face(f);
      const Index n = r.mesh.face_size(f);
      for (Index i = 0; i < n; ++i) ++uses[std::minmax(c[i], c[(i + 1) % n])];
    }
    for (const auto& [e, k] : uses)
      if (k == 1) on_boundary[e.first] = on_boundary[e.second] = 1;
  }
  for (std::size_t v = 0; v < out.size(); ++v) {
    // The seam is the output's boundary on the cut: a vertex inside the
    // output that lies on the cut (a net node next to a corner of the cut,
    // where a feature chain meets it, the output's boundary cutting across)
    // is no seam vertex as it stands: mend_seam_corners makes it one or
    // takes it out.
    if (!on_boundary[v]) {
      inner[v] = out[v];
      out[v] = 0;
    }
    if (out[v] || !on_boundary[v]) continue;
    const SurfacePoint& sp = r.vertex_points[v];
    if (sp.kind == SurfacePoint::Kind::Face) {
      int side = -1;
      for (int i = 0; i < 3; ++i)
        if (m.is_boundary_halfedge(3 * sp.element + Index((i + 1) % 3)) && (side < 0 || sp.bary[i] < sp.bary[side]))
          side = i;
      if (side >= 0) {
        const Index h = 3 * sp.element + Index((side + 1) % 3);
        out[v] = flags_of(m.from(h)) & flags_of(m.to(h));
      }
    } else if (sp.kind == SurfacePoint::Kind::Edge) {
      const Index a = m.from(sp.element), b = m.to(sp.element);
      if (m.is_boundary_vertex(a) && m.is_boundary_vertex(b)) out[v] = flags_of(a) & flags_of(b);
    }
  }
  return out;
}

}  // namespace

SymmetricPart cut_for_symmetry(const LoadedMesh& mesh, const SymmetryOptions& options, const Progress& progress) {
  StageClock clock;
  const TriMesh& full = mesh.prepared.mesh;
  Vec3 lo = full.position(0), hi = lo;
  for (const Vec3& p : full.positions()) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const std::vector<SymmetryPlane> planes = symmetry_planes(options, lo + full.origin(), hi + full.origin());
  HQUAD_ASSERT(!planes.empty(), "cut_for_symmetry: symmetry is off");
  SymmetricPart out;
  out.report.diagonal = full.bbox_diagonal();
  out.input_boundary_loops = Index(full.boundary_loops().size());
  out.input_euler = 0;
  for (const TriMesh::ComponentInfo& ci : full.components()) out.input_euler += ci.euler_characteristic;
  out.report.tolerance = options.tolerance;

  PolyMesh cut = model_triangles(full);
  std::vector<std::uint8_t> flags;
  std::vector<Index> to_full(full.num_vertices());
  for (Index v = 0; v < full.num_vertices(); ++v) to_full[v] = v;
  for (std::size_t k = 0; k < planes.size(); ++k) {
    SymmetryPlaneReport pr;
    pr.plane = planes[k];
    pr.input_distance = mirror_distance(full, planes[k]);
    CutMesh c = cut_by_plane(cut, flags, planes[k], int(k));
    pr.new_vertices = c.new_vertices;
    pr.snapped_vertices = c.snapped_vertices;
    std::vector<Index> next(c.source.size(), kInvalid);
    for (std::size_t v = 0; v < c.source.size(); ++v)
      if (c.source[v] != kInvalid) next[v] = to_full[c.source[v]];
    to_full = std::move(next);
    cut = std::move(c.mesh);
    flags = std::move(c.on_planes);
    out.report.planes.push_back(pr);
  }
  out.on_planes = flags;
  out.to_input.resize(to_full.size(), kInvalid);
  for (std::size_t v = 0; v < to_full.size(); ++v)
    if (to_full[v] != kInvalid) out.to_input[v] = mesh.prepared.mesh_to_input[to_full[v]];

  out.part.source = mesh.source;
  out.part.input = cut;
  PrepareOptions po;
  po.weld_tolerance = 0;  // the whole input was welded; the cut shares its points by index
  out.part.prepared = prepare_mesh(cut, po);

  const TriMesh& pm = out.part.prepared.mesh;
  for (Index f = 0; f < pm.num_faces(); ++f) out.part_area += pm.face_area(f);
  out.seam_lengths.assign(planes.size(), 0.0);
  for (Index h = 0; h < pm.num_halfedges(); ++h) {
    if (!pm.is_boundary_halfedge(h)) continue;
    const std::uint8_t both = out.on_planes[out.part.prepared.mesh_to_input[pm.from(h)]] &
                              out.on_planes[out.part.prepared.mesh_to_input[pm.to(h)]];
    for (std::size_t k = 0; k < planes.size(); ++k)
      if (both & (1u << k)) out.seam_lengths[k] += (pm.position(pm.to(h)) - pm.position(pm.from(h))).norm();
  }

  double worst = 0;
  for (const SymmetryPlaneReport& pr : out.report.planes) worst = std::max(worst, pr.input_distance.max_distance);
  out.report.input_symmetric = worst <= options.tolerance * out.report.diagonal;
  char buf[96];
  std::snprintf(buf, sizeof buf, "%zu plane(s), part of %u vertices", planes.size(), unsigned(pm.num_vertices()));
  out.report.seconds = clock.lap();
  progress.report_stage("symmetry", out.report.seconds, buf);
  if (!out.report.input_symmetric) {
    for (const SymmetryPlaneReport& pr : out.report.planes) {
      if (pr.input_distance.max_distance <= options.tolerance * out.report.diagonal) continue;
      std::snprintf(buf, sizeof buf, "%.3g (%.3g%% of the diagonal)", pr.input_distance.max_distance,
                    100.0 * pr.input_distance.max_distance / out.report.diagonal);
      progress.report_note("warning: the input is not symmetric about " + pr.plane.describe() +
                           ": its mirror image lies up to " + buf +
                           " from it; the output is made symmetric from the kept side");
    }
  }
  return out;
}

VertexConstraints constraints_on_part(const SymmetricPart& part, const LoadedMesh& mesh,
                                      const VertexConstraints& constraints) {
  const TriMesh& full = mesh.prepared.mesh;
  const TriMesh& pm = part.part.prepared.mesh;
  VertexConstraints out;
  std::map<Index, std::size_t> taken;
  auto add = [&](std::size_t k, bool kept_side) {
    const Vec3 p = full.position(constraints.vertices[k]) + full.origin();
    bool on_kept = true;
    for (const SymmetryPlaneReport& r : part.report.planes) on_kept = on_kept && r.plane.signed_distance(p) >= 0;
    if (on_kept != kept_side) return;
    const Index v = nearest_vertex(pm, onto_kept_side(part.report.planes, p));
    const auto [it, fresh] = taken.emplace(v, k);
    if (fresh) {
      out.vertices.push_back(v);
      out.values.push_back(constraints.values[k]);
    } else if (constraints.values[it->second] != constraints.values[k]) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "the constraints are not symmetric about the plane: those at input vertices %u and %u "
                    "(values %g and %g) are mirror images of one place",
                    unsigned(mesh.prepared.mesh_to_input[constraints.vertices[it->second]]),
                    unsigned(mesh.prepared.mesh_to_input[constraints.vertices[k]]), constraints.values[it->second],
                    constraints.values[k]);
      throw ConstraintError(std::string(buf) +
                            "; a symmetric field needs one value there (or leave out -c for automatic constraints)");
    }
  };
  for (std::size_t k = 0; k < constraints.vertices.size(); ++k) add(k, true);
  for (std::size_t k = 0; k < constraints.vertices.size(); ++k) add(k, false);
  return out;
}

ConstraintRequest request_on_part(const SymmetricPart& part, const LoadedMesh& mesh, ConstraintRequest request) {
  const std::string& seed = request.auto_seed;
  if (seed.empty() || seed.find(',') != std::string::npos) {
    if (!seed.empty()) {
      // x,y,z: carried to the kept side. A malformed one is left for
      // choose_constraints to refuse with its own message.
      double x = 0, y = 0, z = 0;
      char tail = 0;
      if (std::sscanf(seed.c_str(), "%lf,%lf,%lf%c", &x, &y, &z, &tail) == 3) {
        const Vec3 p = onto_kept_side(part.report.planes, Vec3(x, y, z));
        char buf[96];
        std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g", p.x(), p.y(), p.z());
        request.auto_seed = buf;
      }
    }
    return request;
  }
  std::size_t idx = 0;
  if (!parse_seed_index(seed, idx) || idx >= mesh.prepared.input_to_mesh.size() ||
      mesh.prepared.input_to_mesh[idx] == kInvalid)
    return request;  // choose_constraints on the part refuses it by the same rules
  const TriMesh& full = mesh.prepared.mesh;
  const Vec3 p = onto_kept_side(part.report.planes, full.position(mesh.prepared.input_to_mesh[idx]) + full.origin());
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g", p.x(), p.y(), p.z());
  request.auto_seed = buf;
  return request;
}

AutoConstraintSummary summary_on_input(const SymmetricPart& part, const LoadedMesh&,
                                       const AutoConstraintSummary& on_part) {
  AutoConstraintSummary s = on_part;
  s.seeds.clear();
  s.maxima.clear();
  for (Index v : on_part.seeds)
    if (v < part.to_input.size() && part.to_input[v] != kInvalid) s.seeds.push_back(part.to_input[v]);
  for (const auto& [v, value] : on_part.maxima)
    if (v < part.to_input.size() && part.to_input[v] != kInvalid) s.maxima.emplace_back(part.to_input[v], value);
  return s;
}

RemeshOptions part_options(const SymmetricPart& part, RemeshOptions options) {
  // The seam is a boundary of the cut, not of the input: a failure by it (an
  // octopus eye cut in half, smaller than the net) needs the whole part
  // finer, which the local refinement by boundary loops would put off round
  // after round (octopus about y: exit 4 with it).
  options.refine_near_boundary_defects = false;
  // A crease crossing the plane ends at the seam on the part only: its
  // corner there is no corner of the whole surface, and the seam is mended
  // after the mirror (mend_seam_corners). Spliced into the seam it changed
  // the octopus about y at 300 and 400 vertices from 3,942 and 2,637 output
  // vertices to 4,558 and 4,667, and the seam was no longer coarse enough to
  // need the finer part run the tests expect.
  options.extraction.splice_rim_corners = false;
  // A part cut by the seam (half an eye) is no part of the input: a
  // minimal mesh or a spacing of its own there can leave an edge across it
  // between two seam vertices, which no mirror welds (octopus about y at
  // 300 vertices). Cut parts are spaced and kept as before.
  options.part_vertices = 0;
  if (options.spacing > 0) return options;
  const double copies = double(1u << part.report.planes.size());
  // The spacing the pipeline starts from for the whole output (its area
  // estimate), and the vertices each seam shares between two copies.
  const double area = copies * part.part_area;
  const double h = area_spacing(area, double(options.target_vertices));
  double seam = 0;
  for (double l : part.seam_lengths) seam += l / (2.0 * h);
  const double target = double(options.target_vertices) / copies + seam;
  options.target_vertices = std::size_t(std::max(4.0, std::round(target)));
  return options;
}

RemeshResult mirror_part_result(const SymmetricPart& part, RemeshResult on_part, bool quads_only,
                                bool merge_seam_edges) {
  std::vector<std::uint8_t> inner;
  std::vector<std::uint8_t> flags = output_on_planes(part, on_part, inner);
  PolyMesh mesh = std::move(on_part.mesh);
  if (!quads_only) {
    mend_seam_corners(mesh, flags, inner);
  } else if (std::any_of(inner.begin(), inner.end(), [](std::uint8_t f) { return f != 0; })) {
    // Mending would turn quads into triangles; the mirror copy of such a
    // vertex would land on it, so the part is made again finer instead.
    throw InnerSeamEdgeError("symmetric remesh: an output vertex inside the part lies on the plane, so its mirror "
                             "copy would coincide with it");
  }
  std::vector<char> straight = std::move(on_part.straight_vertices);
  for (std::size_t k = part.report.planes.size(); k-- > 0;) {
    if (merge_seam_edges && !quads_only) merge_across_inner_seam_edges(mesh, flags, int(k));
    MirroredMesh m = mirror_and_weld(mesh, flags, straight, part.report.planes[k].plane, int(k));
    mesh = std::move(m.mesh);
    flags = std::move(m.on_planes);
    straight = std::move(m.straight_vertices);
  }
  RemeshResult r = std::move(on_part);
  r.mesh = std::move(mesh);
  r.straight_vertices = std::move(straight);
  r.vertex_points.clear();
  r.check = check_mesh(r.mesh);
  // The part kept its topology and the seam is welded whole, so the output
  // is a manifold; it has the input's boundary loops and Euler
  // characteristic when the input is symmetric (a boundary loop on the other
  // side only is not in the output; one on the kept side only is there twice).
  if (!r.check.manifold())
    throw InternalError("symmetric remesh: the mirrored output is not a manifold (" +
                        std::to_string(r.check.nonmanifold_edges + r.check.nonmanifold_vertices) +
                        " non-manifold edges and vertices); the seam was not welded whole");
  return r;
}

}  // namespace hquad::api
