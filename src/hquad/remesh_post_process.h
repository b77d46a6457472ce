#pragma once
// The checks and passes remesh() applies to every output it considers: the
// topology check against the input (per input component), the face repair
// taken only when it keeps that topology, and the conforming, T-junction
// joining and triangulating post-processes, each checked the same way.
// Internal to the pipeline (remesh.cpp), not part of the library's API.
#include <memory>
#include <vector>

#include "hquad/remesh.h"

namespace hquad::remesh_detail {

/// V - E + F of the output per input component (`points[v]` is output vertex v on the input).
std::vector<long> euler_per_input_component(const TriMesh& m, const PolyMesh& mesh,
                                            const std::vector<SurfacePoint>& points);

/// The output keeps the input's topology: manifold, the Euler characteristic
/// of every input component (`want_chi`), the input's boundary loop count.
/// `check` and `chi` (optional) receive what was measured.
bool keeps_topology(const TriMesh& m, const std::vector<long>& want_chi, const PolyMesh& mesh,
                    const std::vector<SurfacePoint>& points, MeshCheck* check = nullptr,
                    std::vector<long>* chi = nullptr);

/// The face repair on a copy of an output that keeps the topology, taken
/// only if the repaired one keeps it too; when it is not taken, nothing
/// counts as applied. `check` follows the mesh kept.
RepairFacesStats repair_keeping_topology(const TriMesh& m, const std::vector<long>& want_chi,
                                         const RepairFacesOptions& o,
                                         const std::shared_ptr<const InputTriangleGrid>& grid, PolyMesh& mesh,
                                         std::vector<SurfacePoint>& points, std::vector<char>& flags,
                                         std::vector<char>* feature_vertices, MeshCheck& check);

/// The conforming and triangulating post-processes (and the T-junction
/// joining) on `r`, each checked like the extraction. Throws InternalError
/// when a result lost the topology: never a broken file.
void post_process(const TriMesh& m, const std::vector<long>& want_chi, const RemeshOptions& o,
                  const FeatureSkeleton* features, const std::shared_ptr<const InputTriangleGrid>& grid,
                  RemeshResult& r);

/// The output kept, with faces still folded or degenerate: one more repair
/// that may also move a corner part of the way along an edge
/// (RepairFacesOptions::relocate_along_edges). It runs on the kept output
/// only, after every attempt was judged, so it never changes which attempt
/// is kept; an output without defects is left as it is.
void finish_repair(const TriMesh& m, const std::vector<long>& want_chi, const RemeshOptions& o,
                   const FeatureSkeleton* features, const std::shared_ptr<const InputTriangleGrid>& grid,
                   RemeshResult& r);

/// Interior vertices of valence two dissolved from the output kept (after
/// finish_repair; postprocess/dissolve_valence_two.h): feature vertices
/// stay, no face turns against the input, and the result is taken only if
/// it keeps the topology (it always should). Not with quads_only (a quad
/// losing a corner is a triangle) nor with triangulate (two triangles on
/// each other are all such a vertex has). Sets r.valence_two_dissolved.
void dissolve_valence_two_vertices(const TriMesh& m, const std::vector<long>& want_chi, const RemeshOptions& o,
                                   const FeatureSkeleton* features,
                                   const std::shared_ptr<const InputTriangleGrid>& grid, RemeshResult& r);

/// The --quads-only step on the output kept (after finish_repair): every
/// face split into quads, checked like the extraction (InternalError when
/// the topology is lost: never a broken file), then faces left inverted or
/// degenerate repaired by moving vertices only, so every face stays a quad.
void split_quads_only(const TriMesh& m, const std::vector<long>& want_chi, const RemeshOptions& o,
                      const FeatureSkeleton* features, const std::shared_ptr<const InputTriangleGrid>& grid,
                      RemeshResult& r);

}  // namespace hquad::remesh_detail
