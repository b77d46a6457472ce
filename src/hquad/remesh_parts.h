#pragma once
// The attempt loop's handling of input components that get no net of the
// round's spacing (remesh_attempts): the cache of their minimal meshes, the
// parts written as one whatever the net made of them, the minor parts whose
// net still wraps them, and the output vertices on them (which do not
// follow h, so the spacing correction leaves them out). Internal to the
// pipeline, not part of the library's API.
#include <map>
#include <tuple>
#include <utility>
#include <vector>

#include "hquad/extract/flow_graph.h"
#include "hquad/remesh.h"
#include "hquad/remesh_spacing.h"

namespace hquad::remesh_detail {

/// Minimal meshes of parts (minimal_part_mesh), made once per component and
/// vertex count: a part far below one spacing, or a small one no net fits,
/// is written as one in every round that needs it.
class MinimalPartMeshes {
 public:
  /// `min_vertices`: the fewest vertices a minimal mesh gets
  /// (RemeshOptions::minimal_part_vertices).
  MinimalPartMeshes(const TriMesh& m, Index min_vertices) : m_(m), min_vertices_(min_vertices) {}
  /// The minimal mesh of component `c` with about `vertices` vertices
  /// (rounded, at least min_vertices), as input vertex ids.
  const std::vector<Triangle>& get(Index c, double vertices) { return get(c, vertices, min_vertices_, false); }
  /// The same with at least `fewest` vertices instead (and 4, the
  /// tetrahedron), and with `relax` the collapses' turn bound raised where
  /// they stop above the count (MinimalPartOptions::relax_turn): a part
  /// given its share of a small target.
  const std::vector<Triangle>& get(Index c, double vertices, Index fewest, bool relax);

 private:
  const TriMesh& m_;
  Index min_vertices_;
  using Key = std::tuple<Index, Index, bool>;  // component, vertices, relax_turn
  std::map<Key, std::vector<Triangle>> meshes_;
};

/// substitute_input_components on the extraction `ex` (its mesh, points,
/// straight vertices and feature marks), with `tris` (per component, may be
/// empty) for the parts' triangles; the feature chains' output edges are
/// cleared, since the substitution renumbers the vertices they name.
/// Returns the number of output vertices added.
std::size_t substitute_parts(const TriMesh& m, const std::vector<char>& replace,
                             const std::vector<std::vector<Triangle>>& tris, ExtractResult& ex);

/// What substitute_minimal_parts did in a round.
struct RoundParts {
  std::size_t minimal = 0;  ///< parts written as minimal meshes
  std::size_t own = 0;      ///< parts with a spacing of their own
  /// Per component, 1 where it is not spaced as Shared: its vertices do
  /// not follow h.
  std::vector<char> not_shared;
};

/// Parts far below one spacing (PartSpacing::Minimal in `parts`) get their
/// minimal meshes in `ex`, whatever the net made of them. Where the
/// collapses stop so far above the counts asked that the excess is more
/// than 5% of `target` (the net's target count; 0 = none: a given spacing),
/// those stopped early are made with the turn bound relaxed: the octopus's
/// three eyes stop at 23 to 29 vertices for 8 each, 54 of a target of 300.
RoundParts substitute_minimal_parts(const TriMesh& m, const PartSpacings& parts, MinimalPartMeshes& meshes,
                                    ExtractResult& ex, double target = 0);

/// A minor part whose net still wraps it (less than
/// o.minor_net_facing of its area facing as the input: its sheets closer
/// than the lines' stop distance, so lines on one stop lines on the other)
/// gets the minimal mesh of the net's count instead; so does a part with a
/// spacing of its own whose net has less than half that count. Sets
/// not_shared of the parts replaced; returns how many there were.
std::size_t replace_wrapped_parts(const TriMesh& m, const PartSpacings& parts, const RemeshOptions& o,
                                  MinimalPartMeshes& meshes, ExtractResult& ex, std::vector<char>& not_shared);

/// Output vertices of `mesh` on the input components with on[c] set, as the
/// count steering the spacing counts them (with quads_only, the split's
/// V + E + F).
double vertices_on_parts(const TriMesh& m, const PolyMesh& mesh, const std::vector<SurfacePoint>& points,
                         const std::vector<char>& on, const RemeshOptions& o);

}  // namespace hquad::remesh_detail
