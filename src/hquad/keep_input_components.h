#pragma once
// Components the flow-line net could not cut into disks. A part with a few
// input triangles, or smaller than the net's spacing, has no room for a net
// of its own; there the output keeps the part's own input triangles (a
// minimal valid polygon mesh with the part's topology and every vertex on
// the surface) rather than failing the whole run or densifying every part.
#include <vector>

#include "hquad/mesh/poly_mesh.h"
#include "hquad/trace/surface_point.h"

namespace hquad {

/// Per input component, 1 where the output faces on it keep its topology:
/// at least one face, manifold and consistently oriented on their own, the
/// component's Euler characteristic and boundary loop count, and no face
/// reaching another component. `points[v]` is output vertex v on the input.
std::vector<char> components_kept(const TriMesh& m, const PolyMesh& mesh, const std::vector<SurfacePoint>& points);

/// Per input component, the fraction of the output's face area on it that
/// faces as the input does: a face's (Newell) normal within 90 degrees of
/// the sum of the input's normals at its corners (surface_normal at
/// `points`). A net wrapped round a part thinner than its spacing (two
/// sheets closer than the lines' stop distance) agrees on less than all;
/// 1 for a component without faces.
std::vector<double> facing_fraction(const TriMesh& m, const PolyMesh& mesh, const std::vector<SurfacePoint>& points);

/// Output vertices where the mesh is not a manifold: ends of edges used by
/// more than two faces or twice in one direction, corners of faces visiting
/// a vertex twice, and vertices whose faces form more than one fan. These
/// are where the net failed to cut the surface into disks locally (a face
/// wrapped round a thin handle), so the spacing is made finer there.
std::vector<Index> topology_defect_vertices(const PolyMesh& mesh);

/// Replaces the output on every input component c with replace[c] set by
/// the component's input triangles (one output vertex per input vertex, a
/// surface point at it, in model coordinates). Output vertices keep their
/// order (those of replaced components are dropped); `straight` and
/// `marks` (optional, per output vertex) follow, 0 at the new vertices.
/// `part_triangles` (optional, per input component): where not empty, the
/// triangles (input vertex ids of that component, e.g. minimal_part_mesh)
/// written for it instead of all its input triangles, with its well shaped
/// pairs joined into quads (pair_triangles_into_quads).
/// Returns the number of output vertices added.
std::size_t substitute_input_components(const TriMesh& m, const std::vector<char>& replace, PolyMesh& mesh,
                                        std::vector<SurfacePoint>& points, std::vector<char>& straight,
                                        std::vector<char>* marks = nullptr,
                                        const std::vector<std::vector<Triangle>>* part_triangles = nullptr);

}  // namespace hquad
