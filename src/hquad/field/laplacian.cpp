#include "hquad/field/laplacian.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "hquad/errors.h"

namespace hquad {

namespace {

// Grain sizes for the parallel loops: large enough that scheduling is
// negligible next to the per-element work (tens of flops per face/vertex).
constexpr Index kFaceGrain = 4096;
constexpr Index kVertexGrain = 4096;

// tan(theta/2) of the angle between a and b, both nonzero. The two algebraically
// equal forms lose accuracy at opposite ends (theta -> pi and theta -> 0), so
// take the one whose denominator has no cancellation.
double tan_half_angle(const Vec3& a, const Vec3& b) {
  const double cross = a.cross(b).norm();
  const double dot = a.dot(b);
  const double lengths = a.norm() * b.norm();
  if (dot >= 0.0) return cross / (lengths + dot);
  return (lengths - dot) / cross;  // cross > 0 here: the face is not degenerate
}

// Per-halfedge contributions of the halfedge's own face: fwd[h] adds to the
// weight of the directed edge from(h) -> to(h), bwd[h] to to(h) -> from(h).
struct HalfedgeWeights {
  std::vector<double> fwd, bwd;
};

HalfedgeWeights face_weights(const TriMesh& mesh, const LaplacianOptions& options) {
  const Index nf = mesh.num_faces();
  HalfedgeWeights w;
  w.fwd.resize(3 * std::size_t(nf));
  w.bwd.resize(3 * std::size_t(nf));
  const bool cotan = options.weights == LaplacianWeights::Cotan;
  const double diag = mesh.bbox_diagonal() > 0.0 ? mesh.bbox_diagonal() : 1.0;
  tbb::parallel_for(tbb::blocked_range<Index>(0, nf, kFaceGrain), [&](const tbb::blocked_range<Index>& r) {
    for (Index f = r.begin(); f != r.end(); ++f) {
      const Triangle& t = mesh.triangle(f);
      const Vec3 p[3] = {mesh.position(t[0]), mesh.position(t[1]), mesh.position(t[2])};
      // e[i] runs along halfedge 3f+i, from corner i to corner i+1.
      const Vec3 e[3] = {p[1] - p[0], p[2] - p[1], p[0] - p[2]};
      const double len2[3] = {e[0].squaredNorm(), e[1].squaredNorm(), e[2].squaredNorm()};
      const double longest2 = std::max({len2[0], len2[1], len2[2]});
      const double twice_area = e[0].cross(e[1]).norm();
      const std::size_t h0 = 3 * std::size_t(f);
      if (!(twice_area > options.degenerate_tolerance * longest2) || longest2 == 0.0) {
        double fallback = options.degenerate_weight;
        if (!cotan) fallback /= longest2 > 0.0 ? std::sqrt(longest2) : diag;
        for (int i = 0; i < 3; ++i) w.fwd[h0 + i] = w.bwd[h0 + i] = fallback;
        continue;
      }
      if (cotan) {
        // The angle opposite halfedge i sits at corner i+2, between the edges
        // leaving that corner: -e[i+1] and e[i+2]. cot = dot / |cross| and
        // |cross| = 2 * area at every corner.
        for (int i = 0; i < 3; ++i) {
          const double cot = -e[(i + 1) % 3].dot(e[(i + 2) % 3]) / twice_area;
          w.fwd[h0 + i] = w.bwd[h0 + i] = 0.5 * cot;
        }
      } else {
        // Corner i lies between e[i] (leaving it) and -e[i+2] (arriving).
        double th[3];
        for (int i = 0; i < 3; ++i) th[i] = tan_half_angle(e[i], -e[(i + 2) % 3]);
        for (int i = 0; i < 3; ++i) {
          const double inv_len = 1.0 / std::sqrt(len2[i]);
          w.fwd[h0 + i] = th[i] * inv_len;            // angle at from(h)
          w.bwd[h0 + i] = th[(i + 1) % 3] * inv_len;  // angle at to(h)
        }
      }
    }
  });
  return w;
}

// Sorts the (row, value) pairs of one column by row; columns are short
// (valence + 1 entries), so insertion sort beats anything cleverer.
void sort_column(int* rows, double* vals, int n) {
  for (int i = 1; i < n; ++i) {
    const int r = rows[i];
    const double v = vals[i];
    int j = i - 1;
    while (j >= 0 && rows[j] > r) {
      rows[j + 1] = rows[j];
      vals[j + 1] = vals[j];
      --j;
    }
    rows[j + 1] = r;
    vals[j + 1] = v;
  }
}

// The incoming boundary halfedge of boundary vertex v (the one without a twin
// that ends at v): prev of the last outgoing halfedge of the CCW walk.
Index incoming_boundary_halfedge(const TriMesh& mesh, Index v) {
  Index last = kInvalid;
  mesh.for_each_outgoing(v, [&](Index h) { last = h; });
  return TriMesh::prev(last);
}

}  // namespace

Eigen::SparseMatrix<double> laplacian(const TriMesh& mesh, const LaplacianOptions& options) {
  if (!(options.degenerate_tolerance >= 0.0) || !std::isfinite(options.degenerate_tolerance))
    throw OptionError("laplacian: degenerate_tolerance must be finite and >= 0, got " +
                      std::to_string(options.degenerate_tolerance));
  if (!(options.degenerate_weight >= 0.0) || !std::isfinite(options.degenerate_weight))
    throw OptionError("laplacian: degenerate_weight must be finite and >= 0, got " +
                      std::to_string(options.degenerate_weight));
  if (options.weights != LaplacianWeights::Cotan && options.weights != LaplacianWeights::MeanValue)
    throw OptionError("laplacian: unknown weights");

  const Index nv = mesh.num_vertices();
  const HalfedgeWeights w = face_weights(mesh, options);

  // Column j holds L_ij = -w(i -> j) for each neighbour i and L_jj = sum_k w(j -> k);
  // both directions of every edge at j are reachable from j's ring. Count first.
  std::vector<int> col_start(std::size_t(nv) + 1, 0);
  tbb::parallel_for(tbb::blocked_range<Index>(0, nv, kVertexGrain), [&](const tbb::blocked_range<Index>& r) {
    for (Index v = r.begin(); v != r.end(); ++v) {
      if (mesh.vertex_halfedge(v) == kInvalid) continue;
      int n = 1;  // diagonal
      mesh.for_each_outgoing(v, [&](Index) { ++n; });
      if (mesh.is_boundary_vertex(v)) ++n;
      col_start[v + 1] = n;
    }
  });
  for (Index v = 0; v < nv; ++v) col_start[v + 1] += col_start[v];
  const std::size_t nnz = std::size_t(col_start[nv]);
  HQUAD_ASSERT(nnz < std::size_t(std::numeric_limits<int>::max()), "laplacian has too many nonzeros");

  Eigen::SparseMatrix<double> L(nv, nv);
  L.resizeNonZeros(Eigen::Index(nnz));
  std::copy(col_start.begin(), col_start.end(), L.outerIndexPtr());
  int* rows = L.innerIndexPtr();
  double* vals = L.valuePtr();
  tbb::parallel_for(tbb::blocked_range<Index>(0, nv, kVertexGrain), [&](const tbb::blocked_range<Index>& r) {
    for (Index j = r.begin(); j != r.end(); ++j) {
      if (mesh.vertex_halfedge(j) == kInvalid) continue;
      int k = col_start[j];
      double diagonal = 0.0;
      rows[k] = int(j);
      const int diag_slot = k++;
      mesh.for_each_outgoing(j, [&](Index g) {  // g: j -> i
        const Index t = mesh.twin(g);
        const double out = w.fwd[g] + (t != kInvalid ? w.bwd[t] : 0.0);  // w(j -> i)
        const double in = w.bwd[g] + (t != kInvalid ? w.fwd[t] : 0.0);   // w(i -> j)
        diagonal += out;
        rows[k] = int(mesh.to(g));
        vals[k++] = -in;
      });
      if (mesh.is_boundary_vertex(j)) {
        const Index g = incoming_boundary_halfedge(mesh, j);  // i -> j, no twin
        diagonal += w.bwd[g];                                 // w(j -> i)
        rows[k] = int(mesh.from(g));
        vals[k++] = -w.fwd[g];  // w(i -> j)
      }
      vals[diag_slot] = diagonal;
      HQUAD_ASSERT(k == col_start[j + 1], "laplacian column count mismatch");
      sort_column(rows + col_start[j], vals + col_start[j], col_start[j + 1] - col_start[j]);
    }
  });
  return L;
}

}  // namespace hquad
