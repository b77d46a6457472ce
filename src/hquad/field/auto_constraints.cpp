#include "hquad/field/auto_constraints.h"

#include <algorithm>
#include <limits>
#include <queue>
#include <string>

#include <tbb/parallel_invoke.h>

#include "hquad/errors.h"
#include "hquad/mesh/edge_paths.h"

namespace hquad {

namespace {

// Normalises f per component so its largest value is 1, and returns its
// strict local maxima (vertices with faces, f > 0, above every neighbour).
std::vector<Index> normalised_maxima(const TriMesh& m, VertexData<double>& f) {
  const Index nv = m.num_vertices();
  std::vector<double> top(m.num_components(), 0.0);
  for (Index v = 0; v < nv; ++v)
    if (m.vertex_component(v) != kInvalid) top[m.vertex_component(v)] = std::max(top[m.vertex_component(v)], f[v]);
  for (Index v = 0; v < nv; ++v) {
    const Index c = m.vertex_component(v);
    if (c != kInvalid && top[c] > 0) f[v] /= top[c];
  }
  std::vector<Index> maxima;
  for (Index v = 0; v < nv; ++v) {
    if (m.vertex_halfedge(v) == kInvalid) continue;
    bool is_max = f[v] > 0;
    m.for_each_neighbour(v, [&](Index w) { is_max = is_max && f[w] < f[v]; });
    if (is_max) maxima.push_back(v);
  }
  return maxima;
}

}  // namespace

AutoConstraints auto_constraints(const TriMesh& m, const AutoConstraintOptions& options) {
  if (!(options.single_maximum_tolerance >= 0 && options.single_maximum_tolerance < 1))
    throw OptionError("auto constraints: single_maximum_tolerance must be in [0, 1), got " +
                      std::to_string(options.single_maximum_tolerance));
  AutoConstraints out;
  const Index nv = m.num_vertices();
  // Seeds: the user's, then one per remaining component.
  std::vector<Index> seed_of(m.num_components(), kInvalid);
  for (Index s : options.seeds) {
    if (s >= nv || m.vertex_component(s) == kInvalid)
      throw ConstraintError("auto seed: vertex " + std::to_string(s) + " is not a vertex of the mesh");
    Index& slot = seed_of[m.vertex_component(s)];
    if (slot != kInvalid && slot != s)
      throw ConstraintError("auto seed: vertices " + std::to_string(slot) + " and " + std::to_string(s) +
                            " lie on the same component; give one seed per component");
    slot = s;
  }
  // The seed sweeps (a serial Dijkstra each) and the right-hand side do not
  // depend on each other: on two cores the one runs beside the other. Each
  // writes only its own data, so the result is the same on any thread count.
  VertexData<double> rhs(nv);
  tbb::parallel_invoke(
      [&] {
        for (Index v = 0; v < nv; ++v) {
          const Index c = m.vertex_component(v);
          if (c == kInvalid || seed_of[c] != kInvalid) continue;
          // The farthest vertex from an arbitrary one lies on the tip of a protrusion.
          const std::vector<double> d = edge_distances(m, {v});
          Index far = v;
          for (Index w = 0; w < nv; ++w)
            if (m.vertex_component(w) == c && d[w] > d[far]) far = w;
          seed_of[c] = far;
        }
      },
      [&] {
        // Right-hand side |L x|: the mean-curvature normal's length times the vertex area.
        const Eigen::SparseMatrix<double> L = laplacian(m);
        Eigen::MatrixXd X(nv, 3);
        for (Index v = 0; v < nv; ++v) X.row(v) = m.position(v).transpose();
        const Eigen::MatrixXd LX = L * X;
        for (Index v = 0; v < nv; ++v) rhs[v] = LX.row(v).norm();
      });
  out.seeds = seed_of;

  HarmonicOptions ho;
  ho.weights = options.weights;
  // Only the positions of f's maxima and their values matter, not 12
  // digits: a looser tolerance also keeps the iteration clear of its
  // rounding floor, which a right-hand side of this size can reach before 1e-12.
  ho.tolerance = 1e-7;
  // The asymmetric mean-value system goes to UMFPACK: BiCGSTAB can break
  // down on this right-hand side.
  if (ho.weights == LaplacianWeights::MeanValue && nv < 300000) ho.solver = HarmonicSolverKind::Direct;
  HarmonicSolver solver(m, out.seeds, ho);
  // A component with a single maximum gets it at value 1 (the normalised
  // top) however accurate f is, so only its place matters, which the
  // iteration has long found: where every component shows one at the loose
  // tolerance, the solve stops there. Elsewhere the values of several
  // maxima shape the field, and the solve goes on to 1e-7 exactly as
  // without the question (bit for bit).
  auto one_maximum_each = [&](const VertexData<double>& trial) {
    VertexData<double> g = trial;
    std::vector<Index> count(m.num_components(), 0);
    for (Index v : normalised_maxima(m, g)) ++count[m.vertex_component(v)];
    for (Index c = 0; c < m.num_components(); ++c)
      if (count[c] != 1) return false;
    return true;
  };
  VertexData<double> f =
      options.single_maximum_tolerance > 0
          ? solver.solve_until(std::vector<double>(out.seeds.size(), 0.0), rhs, options.single_maximum_tolerance,
                               one_maximum_each, &out.poisson_stopped_early)
          : solver.solve(std::vector<double>(out.seeds.size(), 0.0), rhs);
  out.poisson_iterations = solver.linear_solver().last_stats().iterations;

  // Normalised per component so values are comparable with "max" = 1; its
  // strict local maxima.
  std::vector<Index> maxima = normalised_maxima(m, f);
  out.raw_maxima = maxima.size();
  // Cluster: the highest maximum of each neighbourhood represents it.
  std::sort(maxima.begin(), maxima.end(), [&](Index a, Index b) { return f[a] > f[b] || (f[a] == f[b] && a < b); });
  const double radius = options.cluster_radius > 0 ? options.cluster_radius : 0.05 * m.bbox_diagonal();
  std::vector<char> covered(nv, 0);
  for (Index v : maxima) {
    if (covered[v]) continue;
    out.maxima.push_back(v);
    const std::vector<double> d = edge_distances(m, {v}, kInvalid, nullptr, radius);
    for (Index w = 0; w < nv; ++w)
      if (d[w] <= radius) covered[w] = 1;
  }
  // A component with no strict maximum (a tetrahedron, whose other vertices
  // tie) gets its highest vertex other than the seed: with the seed alone
  // the field would be constant there and the run would fail.
  std::vector<char> has_max(m.num_components(), 0);
  for (Index v : out.maxima) has_max[m.vertex_component(v)] = 1;
  std::vector<Index> highest(m.num_components(), kInvalid);
  for (Index v = 0; v < nv; ++v) {
    const Index c = m.vertex_component(v);
    if (c == kInvalid || has_max[c] || v == out.seeds[c] || m.vertex_halfedge(v) == kInvalid) continue;
    if (highest[c] == kInvalid || f[v] > f[highest[c]]) highest[c] = v;
  }
  for (Index v : highest)
    if (v != kInvalid) out.maxima.push_back(v);
  for (Index s : out.seeds) {
    out.constraints.vertices.push_back(s);
    out.constraints.values.push_back(0.0);
  }
  for (Index v : out.maxima) {
    out.constraints.vertices.push_back(v);
    out.constraints.values.push_back(f[v] > 0 ? f[v] : 1.0);
  }
  out.poisson = std::move(f);
  return out;
}

}  // namespace hquad
