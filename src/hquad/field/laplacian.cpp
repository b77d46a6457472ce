#include "hquad/field/laplacian.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "hquad/errors.h"
#include "hquad/field/sparse_solver.h"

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
// Cotan weights are symmetric, so they keep one array (bwd aliases fwd).
struct HalfedgeWeights {
  detail::LargeVector<double> fwd, bwd_storage;
  bool symmetric = true;
  double to(Index h) const { return fwd[h]; }  // contribution to w(from(h) -> to(h))
  double back(Index h) const { return symmetric ? fwd[h] : bwd_storage[h]; }  // to w(to(h) -> from(h))
};

HalfedgeWeights face_weights(const TriMesh& mesh, const LaplacianOptions& options) {
  const Index nf = mesh.num_faces();
  HalfedgeWeights w;
  const bool cotan = options.weights == LaplacianWeights::Cotan;
  w.symmetric = cotan;
  w.fwd.resize(3 * std::size_t(nf));
  if (!cotan) w.bwd_storage.resize(3 * std::size_t(nf));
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
        for (int i = 0; i < 3; ++i) {
          w.fwd[h0 + i] = fallback;
          if (!cotan) w.bwd_storage[h0 + i] = fallback;
        }
        continue;
      }
      if (cotan) {
        // The angle opposite halfedge i sits at corner i+2, between the edges
        // leaving that corner: -e[i+1] and e[i+2]. cot = dot / |cross| and
        // |cross| = 2 * area at every corner.
        for (int i = 0; i < 3; ++i) w.fwd[h0 + i] = -0.5 * e[(i + 1) % 3].dot(e[(i + 2) % 3]) / twice_area;
      } else {
        // Corner i lies between e[i] (leaving it) and -e[i+2] (arriving).
        double th[3];
        for (int i = 0; i < 3; ++i) th[i] = tan_half_angle(e[i], -e[(i + 2) % 3]);
        for (int i = 0; i < 3; ++i) {
          const double inv_len = 1.0 / std::sqrt(len2[i]);
          w.fwd[h0 + i] = th[i] * inv_len;                      // angle at from(h)
          w.bwd_storage[h0 + i] = th[(i + 1) % 3] * inv_len;    // angle at to(h)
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

// Calls f(i, w(j -> i), w(i -> j)) for every neighbour i of vertex j: both
// directions of every edge at j are reachable from j's ring.
template <class F>
void for_each_edge_weight(const TriMesh& mesh, const HalfedgeWeights& w, Index j, F&& f) {
  mesh.for_each_outgoing(j, [&](Index g) {  // g: j -> i
    const Index t = mesh.twin(g);
    const double out = w.to(g) + (t != kInvalid ? w.back(t) : 0.0);
    const double in = w.back(g) + (t != kInvalid ? w.to(t) : 0.0);
    f(mesh.to(g), out, in);
  });
  if (mesh.is_boundary_vertex(j)) {
    const Index g = incoming_boundary_halfedge(mesh, j);  // i -> j, no twin
    f(mesh.from(g), w.back(g), w.to(g));
  }
}

// Columns `columns[c]` (vertex ids) of L, restricted to the rows of vertices
// with row_of[v] != kInvalid (renumbered to row_of[v]; nullptr: all rows,
// unrenumbered), as an nrows x columns.size() matrix. Column j holds
// L_ij = -w(i -> j) for each neighbour i and L_jj = sum_k w(j -> k).
Eigen::SparseMatrix<double> assemble_columns(const TriMesh& mesh, const HalfedgeWeights& w,
                                             const std::vector<Index>& columns, const VertexData<Index>* row_of,
                                             Index nrows) {
  const Index nc = Index(columns.size());
  auto row = [&](Index v) { return row_of ? (*row_of)[v] : v; };
  std::vector<int> col_start(std::size_t(nc) + 1, 0);
  tbb::parallel_for(tbb::blocked_range<Index>(0, nc, kVertexGrain), [&](const tbb::blocked_range<Index>& r) {
    for (Index c = r.begin(); c != r.end(); ++c) {
      const Index j = columns[c];
      if (mesh.vertex_halfedge(j) == kInvalid) continue;
      int n = row(j) != kInvalid ? 1 : 0;
      for_each_edge_weight(mesh, w, j, [&](Index i, double, double) { n += row(i) != kInvalid; });
      col_start[c + 1] = n;
    }
  });
  for (Index c = 0; c < nc; ++c) col_start[c + 1] += col_start[c];
  const std::size_t nnz = std::size_t(col_start[nc]);
  HQUAD_ASSERT(nnz < std::size_t(std::numeric_limits<int>::max()), "laplacian has too many nonzeros");

  Eigen::SparseMatrix<double> L(nrows, nc);
  L.resizeNonZeros(Eigen::Index(nnz));
  std::copy(col_start.begin(), col_start.end(), L.outerIndexPtr());
  int* rows = L.innerIndexPtr();
  double* vals = L.valuePtr();
  detail::advise_huge_pages(rows, nnz * sizeof(int));  // before the first write
  detail::advise_huge_pages(vals, nnz * sizeof(double));
  tbb::parallel_for(tbb::blocked_range<Index>(0, nc, kVertexGrain), [&](const tbb::blocked_range<Index>& r) {
    for (Index c = r.begin(); c != r.end(); ++c) {
      const Index j = columns[c];
      if (mesh.vertex_halfedge(j) == kInvalid) continue;
      int k = col_start[c];
      double diagonal = 0.0;
      int diag_slot = -1;
      if (row(j) != kInvalid) {
        rows[k] = int(row(j));
        diag_slot = k++;
      }
      for_each_edge_weight(mesh, w, j, [&](Index i, double out, double in) {
        diagonal += out;
        if (row(i) == kInvalid) return;
        rows[k] = int(row(i));
        vals[k++] = -in;
      });
      if (diag_slot >= 0) vals[diag_slot] = diagonal;
      HQUAD_ASSERT(k == col_start[c + 1], "laplacian column count mismatch");
      sort_column(rows + col_start[c], vals + col_start[c], col_start[c + 1] - col_start[c]);
    }
  });
  return L;
}

void check_options(const LaplacianOptions& options) {
  if (!(options.degenerate_tolerance >= 0.0) || !std::isfinite(options.degenerate_tolerance))
    throw OptionError("laplacian: degenerate_tolerance must be finite and >= 0, got " +
                      std::to_string(options.degenerate_tolerance));
  if (!(options.degenerate_weight >= 0.0) || !std::isfinite(options.degenerate_weight))
    throw OptionError("laplacian: degenerate_weight must be finite and >= 0, got " +
                      std::to_string(options.degenerate_weight));
  if (options.weights != LaplacianWeights::Cotan && options.weights != LaplacianWeights::MeanValue)
    throw OptionError("laplacian: unknown weights");
}

// The vertices with index[v] != kInvalid, ordered by index; checks that the
// indices are exactly 0..n-1.
std::vector<Index> invert(const VertexData<Index>& index, const char* name) {
  std::vector<Index> order;
  for (Index v = 0; v < index.size(); ++v)
    if (index[v] != kInvalid) order.push_back(v);
  std::vector<Index> inverse(order.size(), kInvalid);
  for (Index v : order) {
    HQUAD_ASSERT(index[v] < order.size() && inverse[index[v]] == kInvalid,
                 std::string("laplacian_blocks: ") + name + " is not a numbering 0..n-1");
    inverse[index[v]] = v;
  }
  return inverse;
}

}  // namespace

Eigen::SparseMatrix<double> laplacian(const TriMesh& mesh, const LaplacianOptions& options) {
  check_options(options);
  std::vector<Index> all(mesh.num_vertices());
  for (Index v = 0; v < mesh.num_vertices(); ++v) all[v] = v;
  return assemble_columns(mesh, face_weights(mesh, options), all, nullptr, mesh.num_vertices());
}

LaplacianBlocks laplacian_blocks(const TriMesh& mesh, const VertexData<Index>& free_index,
                                 const VertexData<Index>& fixed_index, const LaplacianOptions& options) {
  check_options(options);
  HQUAD_ASSERT(free_index.size() == mesh.num_vertices() && fixed_index.size() == mesh.num_vertices(),
               "laplacian_blocks: index arrays need one entry per vertex");
  for (Index v = 0; v < mesh.num_vertices(); ++v)
    HQUAD_ASSERT(free_index[v] == kInvalid || fixed_index[v] == kInvalid,
                 "laplacian_blocks: a vertex is both free and fixed");
  const std::vector<Index> free_vertices = invert(free_index, "free_index");
  const std::vector<Index> fixed_vertices = invert(fixed_index, "fixed_index");
  const HalfedgeWeights w = face_weights(mesh, options);
  const Index nfree = Index(free_vertices.size());
  // Built in place (guaranteed copy elision): Eigen 3.4's SparseMatrix has no
  // move operations, so any named intermediate would be copied.
  return LaplacianBlocks{assemble_columns(mesh, w, free_vertices, &free_index, nfree),
                         assemble_columns(mesh, w, fixed_vertices, &free_index, nfree)};
}

}  // namespace hquad
