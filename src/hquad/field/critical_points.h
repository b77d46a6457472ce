#pragma once
// Critical points of a piecewise-linear scalar field and the Morse relation
// chi = #min - #saddle + #max (paper section 4.3, eq. 12), exact on meshes
// with flat edges (constraint curves and loops) and with boundary.
#include <vector>

#include "hquad/mesh/tri_mesh.h"
#include "hquad/types.h"

namespace hquad {

enum class CriticalKind { Regular, Minimum, Maximum, Saddle };

/// One critical set: a plateau (a connected set of vertices joined by edges
/// whose endpoints have exactly equal u; usually a single vertex) together
/// with its topological index.
struct CriticalSet {
  /// The plateau's vertices, ascending; one vertex for an isolated critical point.
  std::vector<Index> vertices;
  CriticalKind kind = CriticalKind::Regular;
  /// Index of the plateau on the surface doubled across its boundary: 2 for an
  /// interior extremum, -2m for an interior saddle of multiplicity m, 1 for a
  /// boundary extremum, -m for a boundary saddle of multiplicity m (a boundary
  /// point counts half, its mirror image the other half). 0 for regular sets.
  int index_doubled = 0;
  /// Some vertex of the plateau lies on the mesh boundary.
  bool on_boundary = false;
  /// No neighbour of the plateau is lower / higher: a local minimum / maximum
  /// as a set, even when it is Morse-regular (an extremal loop has index 0
  /// and kind Regular, yet gradient lines leave or reach it).
  bool lower_link_empty = false;
  bool upper_link_empty = false;
  Index component = kInvalid;
  double value = 0.0;  ///< u on the plateau
  /// Saddle multiplicity or extremum count in the units of the totals below:
  /// |index_doubled| / 2 for interior sets, |index_doubled| on the boundary.
  int multiplicity() const {
    const int a = index_doubled < 0 ? -index_doubled : index_doubled;
    return on_boundary ? a : a / 2;
  }
};

/// Critical counts of one connected component (or of the whole mesh).
struct CriticalCounts {
  /// Interior sets; saddles (and, in degenerate cases, extrema) with multiplicity.
  Index minima = 0, maxima = 0, saddles = 0;
  /// Sets touching the boundary, in half-units (see CriticalSet::index_doubled).
  Index boundary_minima = 0, boundary_maxima = 0, boundary_saddles = 0;
  /// Sum of index_doubled over the sets, and 2 * chi of the component.
  long index_doubled_sum = 0;
  long twice_euler_characteristic = 0;
  /// index_doubled_sum == twice_euler_characteristic, i.e.
  /// 2 (min - saddles + max) + (bmin - bsaddles + bmax) == 2 chi; on a closed
  /// surface chi = min - saddles + max.
  bool morse_ok = false;
};

struct CriticalPoints {
  /// Kind of each vertex: the kind of its critical set, Regular otherwise
  /// (and for vertices without faces).
  VertexData<CriticalKind> vertex_kind;
  /// Index into `sets` of each vertex's set, kInvalid if it belongs to none.
  VertexData<Index> vertex_set;
  /// Every plateau that is critical (index != 0) or extremal (empty lower or
  /// upper link), ordered by smallest vertex id.
  std::vector<CriticalSet> sets;
  /// Counts per connected component (indexed by component id) and in total.
  std::vector<CriticalCounts> components;
  CriticalCounts total;
  /// Every component satisfies the (doubled) Morse relation exactly.
  bool morse_ok = false;
};

/// Classifies the critical sets of the piecewise-linear field u (one value per
/// vertex). Plateaus are the connected components of the graph of flat edges
/// (u exactly equal at both ends); each is classified as a whole, so a
/// constraint loop is not mistaken for a chain of extrema and an open
/// constraint curve is one extremum. The index of plateau P at value c is
/// chi(P) - chi(L-(P)) with L-(P) its lower link; it is evaluated as the Euler
/// characteristic of P's lower star (the simplices whose highest vertex lies
/// in P, ties between non-adjacent vertices broken by vertex id). That equals
/// the link formula whenever P's link is a 1-manifold meeting the boundary
/// only where P does, and makes the sum over all plateaus exactly chi of the
/// mesh in every case. (Taken literally, with L- intersected with all boundary
/// vertices and edges, the doubled link formula glues too much: a boundary
/// vertex beside a corner, whose ring reaches the other side's boundary, came
/// out as a spurious boundary extremum.) Minimum: index > 0 and no
/// lower neighbour; Maximum: index > 0 and no higher one; Saddle: index < 0,
/// multiplicity -index; otherwise Regular (index 0). Boundaries are handled by
/// doubling the surface across them: index_d = 2 index(P) - chi(lower star of
/// P restricted to the boundary).
/// Zero-area faces count like any other face (the classification is purely
/// combinatorial). Deterministic, parallel over vertices.
/// Throws InternalError if u.size() != #vertices or u has a non-finite value.
CriticalPoints classify_critical_points(const TriMesh& mesh, const VertexData<double>& u);

}  // namespace hquad
