#include "hquad/remesh_spacing.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hquad/mesh/ring_signs.h"
#include "hquad/postprocess/pair_odd_faces.h"
#include "hquad/postprocess/split_into_quads.h"
#include "hquad/vertex_floor.h"

namespace hquad {

double surface_area(const TriMesh& m) {
  double area = 0;
  for (Index f = 0; f < m.num_faces(); ++f) area += m.face_area(f);
  return area;
}

double area_spacing(double area, double vertices) { return std::sqrt(1.08 * area / vertices); }

}  // namespace hquad

namespace hquad::remesh_detail {

namespace {

// Distances along the input's edges from the vertices in `queue` (at their
// `dist`), breadth first up to `radius`; `queue` grows with every vertex
// reached. Not a shortest path search: a vertex is queued again whenever it
// is reached shorter, which within a few spacings costs less than a heap.
void spread_distances(const TriMesh& m, double radius, std::vector<double>& dist, std::vector<Index>& queue) {
  for (std::size_t k = 0; k < queue.size(); ++k) {
    const Index v = queue[k];
    m.for_each_neighbour(v, [&](Index w) {
      const double d = dist[v] + (m.position(w) - m.position(v)).norm();
      if (d < dist[w] && d <= radius) {
        dist[w] = d;
        queue.push_back(w);
      }
    });
  }
}

// The vertex count a net of spacings h1, h2 has on each component: about
// 1.08 times the integral of 1 / (h1 h2) (area_spacing's 8% for the ends of
// stopped lines and the fans).
std::vector<double> net_vertices_per_component(const TriMesh& m, const SpacingField& sf) {
  std::vector<double> n(m.num_components(), 0);
  for (Index f = 0; f < m.num_faces(); ++f) {
    double inv = 0;
    for (Index v : m.triangle(f)) inv += 1.0 / (sf.h1[v] * sf.h2[v]);
    n[m.face_component(f)] += 1.08 * m.face_area(f) * inv / 3.0;
  }
  return n;
}

// What the round reports (PartSpacings), and the count each component gets
// at the round's spacing, which only spacing_for needs.
struct Classified : PartSpacings {
  std::vector<double> raw_vertices;
};

// Which components are minor parts with a spacing of their own (or a
// minimal mesh), from their count at the round's spacing (before the cap).
Classified classify_parts(const TriMesh& m, const SpacingField& sf, const std::vector<double>& area,
                          const RemeshOptions& o) {
  const Index nc = m.num_components();
  Classified p;
  p.kind.assign(nc, PartSpacing::Shared);
  p.raw_vertices.assign(nc, 0);
  p.net_vertices.assign(nc, 0);
  p.minor.assign(nc, 0);
  p.shared_vertices.assign(nc, 0);
  if (nc < 2 || !spaces_parts(o)) return p;
  std::vector<double> part_floor(nc, 0);
  for (Index c = 0; c < nc; ++c) part_floor[c] = double(smallest_mesh_vertices(m.components()[c]));
  p.raw_vertices = net_vertices_per_component(m, sf);
  p.net_vertices = p.raw_vertices;
  const Index big = Index(std::max_element(area.begin(), area.end()) - area.begin());
  const double largest = area[big];
  // "Far below one spacing" is measured with the largest part's mean
  // spacing, isotropic: eq. 13's curvature (relative to the whole model's
  // size) makes every small part look finely curved.
  const double density = p.raw_vertices[big] / largest;
  for (Index c = 0; c < nc; ++c) p.shared_vertices[c] = area[c] * density;
  std::vector<Index> candidates, minimal;
  for (Index c = 0; c < nc; ++c) {
    if (!(area[c] <= o.minor_part_area * largest)) continue;
    p.minor[c] = 1;
    if (p.shared_vertices[c] < o.minimal_part_below) {
      p.kind[c] = PartSpacing::Minimal;
      p.net_vertices[c] = double(o.minimal_part_vertices);
      minimal.push_back(c);
    } else if (p.raw_vertices[c] < o.part_vertices) {
      candidates.push_back(c);
    }
  }
  // All of them together get at most half of the target's count: parts
  // beyond that are spaced as the rest (a model of many small parts).
  // The minimal meshes first: beyond that half (ogre at 300 vertices: 43
  // parts of 8, 344 vertices) each gets its share, down to the fewest a
  // valid mesh of it has (part_floor), and the parts with a spacing of
  // their own share what they leave.
  double wanted = o.part_vertices;
  if (o.target_vertices > 0 && !(o.spacing > 0)) {
    double budget = 0.5 * net_target_vertices(o);
    if (double(minimal.size()) * double(o.minimal_part_vertices) > budget) {
      const double share = budget / double(minimal.size());
      for (Index c : minimal) p.net_vertices[c] = std::max(part_floor[c], std::floor(share));
    }
    for (Index c : minimal) budget -= p.net_vertices[c];
    budget = std::max(budget, 0.0);
    if (double(candidates.size()) * wanted > budget) wanted = budget / double(candidates.size());
  }
  for (Index c : candidates) {
    const double raw = p.raw_vertices[c];
    if (raw < wanted && raw > 0) {
      p.kind[c] = PartSpacing::Own;
      p.net_vertices[c] = wanted;
    }
  }
  return p;
}

}  // namespace

double PartSpacings::fixed_vertices() const {
  double n = 0;
  for (std::size_t c = 0; c < kind.size(); ++c)
    if (kind[c] != PartSpacing::Shared) n += net_vertices[c];
  return n;
}

bool PartSpacings::any() const {
  return std::any_of(kind.begin(), kind.end(), [](PartSpacing k) { return k != PartSpacing::Shared; });
}

CriticalSeeds seeds_from(const TriMesh& m, const CriticalPoints& cp, const VertexData<double>& u) {
  CriticalSeeds s;
  for (const CriticalSet& set : cp.sets) {
    if (set.vertices.size() == 1) {
      const Index v = set.vertices[0];
      if (set.kind == CriticalKind::Minimum) s.minima.push_back(v);
      else if (set.kind == CriticalKind::Maximum) s.maxima.push_back(v);
      else if (set.kind == CriticalKind::Saddle) s.saddles.push_back(v);
      continue;
    }
    if (set.lower_link_empty || set.upper_link_empty) {
      s.flat_extrema.push_back(set.vertices);
    } else if (set.kind == CriticalKind::Saddle) {
      // A saddle plateau (a saddle with flat edges) had no seeds and vanished
      // from the output: seed it as a saddle at the plateau vertex whose ring
      // shows most of its up and down runs (interior vertices first).
      Index best = set.vertices.front();
      int best_score = -1;
      for (Index v : set.vertices) {
        const int score = 2 * ring_signs(m, u, v).changes + (m.is_boundary_vertex(v) ? 0 : 1);
        if (score > best_score) {
          best_score = score;
          best = v;
        }
      }
      s.saddles.push_back(best);
    }
  }
  return s;
}

DirectionalCurvature spacing_curvature(const TriMesh& m, const GradientField& grad, const CurvatureField* given) {
  if (given) return directional_curvature(m, *given, grad.g1, grad.g2, SpacingOptions{}.smoothing_steps);
  return directional_curvature(m, estimate_curvature(m), grad.g1, grad.g2, SpacingOptions{}.smoothing_steps);
}

// Per-vertex spacings h1, h2 (paper section 5.3: eq. 13 and a smaller h near
// critical points), capped on small components so each still gets a few
// rings of lines.
SpacingField spacing_for(const TriMesh& m, const DirectionalCurvature* curvature, double h,
                         const CriticalSeeds& seeds, const RemeshOptions& o, const std::vector<double>& scale,
                         const std::vector<double>* local, const std::vector<double>* sizing, PartSpacings* parts) {
  std::vector<Index> critical = seeds.minima;
  critical.insert(critical.end(), seeds.maxima.begin(), seeds.maxima.end());
  critical.insert(critical.end(), seeds.saddles.begin(), seeds.saddles.end());
  SpacingOptions so;
  so.h = h;
  so.alpha = o.alpha;
  so.critical_factor = o.critical_factor;
  SpacingField sf = compute_spacing(m, curvature ? *curvature : DirectionalCurvature{}, critical, so);
  const Index nc = m.num_components();
  std::vector<double> area(nc, 0);
  for (Index f = 0; f < m.num_faces(); ++f) area[m.face_component(f)] += m.face_area(f);
  if (sizing && !sizing->empty())
    for (Index v = 0; v < m.num_vertices(); ++v) {
      if (m.vertex_component(v) == kInvalid) continue;
      sf.h1[v] *= (*sizing)[v];
      sf.h2[v] *= (*sizing)[v];
    }
  const Classified p = classify_parts(m, sf, area, o);
  for (Index v = 0; v < m.num_vertices(); ++v) {
    const Index c = m.vertex_component(v);
    if (c == kInvalid) continue;
    const double l = local && !local->empty() ? (*local)[v] : 1.0;
    if (p.kind[c] == PartSpacing::Own) {
      // The part's own field: the round's (with its curvature), scaled to
      // the part's count, so it does not follow h.
      const double s = std::sqrt(p.raw_vertices[c] / p.net_vertices[c]);
      sf.h1[v] = sf.h1[v] * s * scale[c] * l;
      sf.h2[v] = sf.h2[v] * s * scale[c] * l;
      continue;
    }
    const double cap = std::sqrt(area[c] / 24.0);
    sf.h1[v] = std::min(sf.h1[v], cap) * scale[c] * l;
    sf.h2[v] = std::min(sf.h2[v], cap) * scale[c] * l;
  }
  if (parts) *parts = static_cast<const PartSpacings&>(p);
  return sf;
}

std::vector<double> sizing_factors(const TriMesh& m, const VertexData<double>& sizing, double* reference) {
  *reference = 0;
  if (sizing.empty()) return {};
  std::vector<double> f(sizing.size(), 1.0);
  if (std::all_of(sizing.begin(), sizing.end(), [&](double x) { return x == sizing[0]; })) {
    *reference = sizing[0];
    return f;
  }
  // A net of spacing h has about area / h^2 vertices: the reference is the
  // constant spacing with the field's vertex count.
  double area = 0, density = 0;
  for (Index t = 0; t < m.num_faces(); ++t) {
    double inv = 0;
    for (Index v : m.triangle(t)) inv += 1.0 / (sizing[v] * sizing[v]);
    area += m.face_area(t);
    density += m.face_area(t) * inv / 3.0;
  }
  *reference = density > 0 ? std::sqrt(area / density) : sizing[0];
  for (std::size_t v = 0; v < sizing.size(); ++v) f[v] = sizing[v] / *reference;
  return f;
}

// Makes the spacing finer around output vertices (by `factor`, within
// `radius` of each along the input's edges): where faces stayed folded over
// a part thinner than the net, a finer net there follows it.
void refine_around(const TriMesh& m, const std::vector<SurfacePoint>& points, const std::vector<Index>& vertices,
                   double radius, double factor, std::vector<double>& local) {
  if (local.empty()) local.assign(m.num_vertices(), 1.0);
  std::vector<double> dist(m.num_vertices(), std::numeric_limits<double>::infinity());
  std::vector<Index> queue;
  for (Index v : vertices) {
    const SurfacePoint& p = points[v];
    const Index seed = p.kind == SurfacePoint::Kind::Vertex ? p.element
                       : p.kind == SurfacePoint::Kind::Edge ? m.from(p.element)
                                                            : m.triangle(p.element)[0];
    dist[seed] = 0;
    queue.push_back(seed);
  }
  spread_distances(m, radius, dist, queue);
  for (Index v = 0; v < m.num_vertices(); ++v)
    if (dist[v] <= radius) local[v] = std::max(0.3, local[v] * factor);
}

std::vector<Index> near_input_boundary(const TriMesh& m, const std::vector<SurfacePoint>& points,
                                       const std::vector<Index>& vertices, double radius) {
  if (vertices.empty()) return {};
  std::vector<double> dist(m.num_vertices(), std::numeric_limits<double>::infinity());
  std::vector<Index> queue;
  for (const auto& loop : m.boundary_loops())
    for (Index he : loop) {
      dist[m.from(he)] = 0;
      queue.push_back(m.from(he));
    }
  // A surface point is as near as the nearest corner of its edge or face.
  spread_distances(m, radius, dist, queue);
  std::vector<Index> out;
  for (Index v : vertices) {
    const SurfacePoint& p = points[v];
    bool near = false;
    if (p.kind == SurfacePoint::Kind::Vertex) near = dist[p.element] <= radius;
    else if (p.kind == SurfacePoint::Kind::Edge) near = dist[m.from(p.element)] <= radius || dist[m.to(p.element)] <= radius;
    else
      for (Index c : m.triangle(p.element)) near = near || dist[c] <= radius;
    if (near) out.push_back(v);
  }
  return out;
}

double shared_target_vertices(double target, double fixed, double floor) {
  return std::max({target - fixed, 0.25 * target, floor});
}

double correction_target_vertices(const RemeshOptions& o, double fixed) {
  const double target = double(o.target_vertices);
  return spaces_parts(o) ? shared_target_vertices(target, fixed) : target - fixed;
}

bool spaces_parts(const RemeshOptions& o) { return o.part_vertices > 0 && !o.quads_only; }

bool split_every_face(const RemeshOptions& o) {
  return o.quads_only && o.quads_method == RemeshOptions::QuadsMethod::SplitEveryFace;
}
bool pairs_triangles(const RemeshOptions& o) {
  return o.quads_only && o.quads_method == RemeshOptions::QuadsMethod::PairTriangles;
}
double net_target_vertices(const RemeshOptions& o) {
  return split_every_face(o) ? double(o.target_vertices) / 4.0 : double(o.target_vertices);
}

double quads_only_count(const PolyMesh& mesh, const std::vector<char>* marks, const RemeshOptions& o) {
  return split_every_face(o) ? double(quads_only_vertex_count(mesh, marks, o.quads_split))
                             : double(pair_odd_faces_vertex_count(mesh, marks, o.quads_pairing));
}

bool fixed_spacing(const RemeshOptions& o) { return o.spacing > 0 || (!o.sizing.empty() && o.target_vertices == 0); }

double first_spacing(const TriMesh& m, const DirectionalCurvature* curvature, const CriticalSeeds& seeds,
                     const std::vector<double>& sizing, double sizing_reference, const RemeshOptions& options) {
  const bool fixed = fixed_spacing(options);
  // The area estimate (area_spacing); later attempts correct from the count.
  // A sizing field enters as factors of its reference spacing, which takes
  // the place of h when the field is used as given.
  // With quads_only a given spacing (or a sizing field as given) is the
  // output's: the net is traced at twice it, and the split halves every edge.
  const double net_factor = split_every_face(options) ? 2.0 : 1.0;
  double h = options.spacing > 0 ? net_factor * options.spacing
             : fixed            ? net_factor * sizing_reference
                                : area_spacing(surface_area(m), net_target_vertices(options));
  if (!fixed && options.alpha > 0) {
    // The curvature-adaptive spacing is h times a factor below 1: a net has
    // about the integral of 1 / (h1 h2) vertices; scale h so that matches.
    const std::vector<double> ones(m.num_components(), 1.0);
    RemeshOptions unit = options;
    unit.critical_factor = 1.0;
    const SpacingField sf = spacing_for(m, curvature, h, seeds, unit, ones, nullptr, &sizing);
    double density = 0;
    for (Index f = 0; f < m.num_faces(); ++f) {
      double inv = 0;
      for (Index v : m.triangle(f)) inv += 1.0 / (sf.h1[v] * sf.h2[v]);
      density += m.face_area(f) * inv / 3.0;
    }
    if (density > 0) h *= std::sqrt(1.08 * density / net_target_vertices(options));
  }
  if (fixed || m.num_components() < 2 || !spaces_parts(options)) return h;
  // Minor parts with a spacing of their own (or a minimal mesh) do not
  // follow h: the rest is made coarser to pay for them. Which parts those
  // are depends on h, so a few rounds (a model without any is left as is).
  const std::vector<double> ones(m.num_components(), 1.0);
  RemeshOptions unit = options;
  unit.critical_factor = 1.0;
  // Shared parts capped at sqrt(area / 24) do not follow h, and drove it
  // past the model's size, which the rounds refuse (beetle at 150: spacing
  // 5.4 on a diagonal of 1.0, exit 3): h stays within the model. Not a
  // tighter bound: at 100 and 200 such a coarse h gives the beetle's
  // nearest count (136), twice the estimate's h gave 486 and 411.
  const double h_most = m.bbox_diagonal();
  for (int round = 0; round < 4; ++round) {
    PartSpacings parts;
    const SpacingField sf = spacing_for(m, curvature, h, seeds, unit, ones, nullptr, &sizing, &parts);
    if (!parts.any()) break;
    const std::vector<double> n = net_vertices_per_component(m, sf);
    double shared = 0, shared_floor = 0;
    for (Index c = 0; c < m.num_components(); ++c)
      if (parts.kind[c] == PartSpacing::Shared) {
        shared += n[c];
        shared_floor += double(smallest_mesh_vertices(m.components()[c]));
      }
    const double rest =
        shared_target_vertices(net_target_vertices(options), parts.fixed_vertices(), shared_floor);
    if (!(shared > 0) || !(rest > 0)) break;
    const double next = std::min(h_most, h * std::sqrt(shared / rest));
    if (next == h) break;
    h = next;
  }
  return h;
}

}  // namespace hquad::remesh_detail
