#pragma once
// Discrete Laplace-Beltrami operators on a triangle mesh (paper section 4.1,
// eqs. 3-6, and section 9.3, eq. 15).
#include <Eigen/SparseCore>

#include "hquad/mesh/tri_mesh.h"
#include "hquad/types.h"

namespace hquad {

/// Edge weights of the discrete Laplacian.
enum class LaplacianWeights {
  /// Discrete harmonic (cotangent) weights, paper eq. 4: symmetric; negative on
  /// edges whose two opposite angles sum to more than pi (non-Delaunay edges).
  Cotan,
  /// Floater's mean-value weights, paper eq. 15: asymmetric, strictly positive,
  /// so a harmonic field has no extrema away from its constraints.
  MeanValue,
};

struct LaplacianOptions {
  /// Which edge weights to assemble. Default: Cotan.
  LaplacianWeights weights = LaplacianWeights::Cotan;
  /// A face is degenerate when 2 * area <= degenerate_tolerance * (longest
  /// edge)^2, i.e. when the sine of its largest angle is about that small or
  /// one of its edges has zero length. Its cotangents (or half-angle tangents)
  /// are then dominated by rounding error, so it contributes only the tiny
  /// fallback weight below instead. Dimensionless, >= 0. Default 1e-10, which
  /// also bounds every cotangent weight by about 1e10.
  double degenerate_tolerance = 1e-10;
  /// Weight a degenerate face gives each of its three edges, so a vertex whose
  /// faces are all degenerate stays coupled to its neighbours and the system
  /// stays nonsingular, while the face acts almost like a slit. Dimensionless
  /// for cotan weights; divided by the face's longest edge (bbox diagonal if
  /// that is zero) for mean-value weights, which have unit 1/length. >= 0.
  /// Default 1e-6.
  double degenerate_weight = 1e-6;
};

/// Assembles the #V x #V matrix L with (L u)_i = sum_j w_ij (u_i - u_j) over
/// the edges (i, j) of the mesh, so the paper's Laplacian is Delta u = -L u
/// (eq. 5) up to its row normalisation, which does not change solutions.
///  - Cotan: w_ij = (cot a + cot b) / 2 over the angles a, b opposite edge ij
///    (one angle on a boundary edge). L is symmetric positive semi-definite,
///    the FEM stiffness matrix of piecewise-linear functions; its kernel is the
///    functions constant on each connected component.
///  - MeanValue: w_ij = (tan(theta/2) + tan(phi/2)) / |x_j - x_i| over the two
///    angles at vertex i beside edge ij (one on a boundary edge). Asymmetric,
///    every w_ij > 0. Unit 1/length.
/// Computed on the mesh's (recentred) positions. Column-major, compressed,
/// sorted row indices, every referenced vertex has an explicit diagonal entry;
/// rows and columns of vertices without faces are empty. Deterministic: the
/// result does not depend on the number of threads.
/// Throws OptionError for a negative or non-finite tolerance or weight.
Eigen::SparseMatrix<double> laplacian(const TriMesh& mesh, const LaplacianOptions& options = {});

/// The blocks of L for a split of the vertices into free and fixed ones (the
/// reduced Dirichlet system of eq. 8), assembled without the full matrix.
struct LaplacianBlocks {
  /// #free x #free: rows and columns of the free vertices (symmetric for cotan).
  Eigen::SparseMatrix<double> free_free;
  /// #free x #fixed: free rows, fixed columns (L_FC; the system is
  /// free_free * u_F = f_F - free_fixed * u_C).
  Eigen::SparseMatrix<double> free_fixed;
};

/// free_index[v] is vertex v's row/column among the free vertices, fixed_index[v]
/// its column among the fixed ones, kInvalid where v is not in that set; each
/// must number its vertices 0..n-1 and no vertex may be in both (vertices in
/// neither are left out). Entries equal laplacian()'s. Throws OptionError as
/// laplacian(), InternalError for inconsistent index arrays.
LaplacianBlocks laplacian_blocks(const TriMesh& mesh, const VertexData<Index>& free_index,
                                 const VertexData<Index>& fixed_index, const LaplacianOptions& options = {});

}  // namespace hquad
