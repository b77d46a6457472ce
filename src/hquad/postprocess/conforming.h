#pragma once
// The conforming post-process of paper section 6.2: the extracted mesh has
// T-junctions (ends of stopped flow lines, a straight angle of one polygon)
// and polygons of five or more sides. In the manner of Alliez et al. 2003,
// every straight-angle vertex becomes a proper corner and every polygon is
// cut into quads, plus a triangle only where its side count stays odd:
//  1. strips: a pentagon (a quad with a T-junction on a side) continues its
//     stopped line straight through the quads beyond to another such
//     pentagon or to the boundary, with a new vertex on each crossed edge;
//  2. groups: two odd faces, next to each other or a face or two apart, are
//     merged into one even polygon (a pentagon beside a pentagon is an
//     octagon, then three quads);
//  3. every face is split optimally (dynamic programming over its chords,
//     scored by corner angles, scaled Jacobian and planarity), never into a
//     face that is degenerate or faces away from the input normal.
#include <cstddef>
#include <vector>

#include "hquad/mesh/poly_mesh.h"
#include "hquad/trace/surface_point.h"

namespace hquad {

struct ConformOptions {
  /// Merge a face that would split with a triangle (any odd face) with
  /// another such face when the merged polygon splits into fewer triangles
  /// than the faces do on their own, e.g. two pentagons, or a pentagon and a
  /// fan triangle. Default true.
  bool pair_faces = true;
  /// The two faces of a pair may be joined through up to this many faces
  /// between them that split well on their own (a pentagon, a quad, a
  /// pentagon become a decagon, then four quads). 0 = only neighbours.
  /// Each bridge face allowed adds about 1% quads on the shared meshes at a
  /// few more skewed quads; the cost grows with the number of paths (at
  /// most 8). Default 2.
  std::size_t max_bridge_faces = 2;
  /// A group is merged only if every quad of its split has a corner sine
  /// of at least this: fewer triangles are not worth badly skewed quads.
  /// Default 0.4 (corners between 23.6 and 156.4 degrees). Against 0.5 it
  /// gives 0.5-1.5% more quads on the shared meshes for a mean scaled
  /// Jacobian 0.003-0.006 lower (docs/PERFORMANCE.md).
  double group_min_sine = 0.4;
  /// Faces are never merged, and strips never cross, an edge where the
  /// faces' normals differ by more than this many degrees: that edge
  /// follows a sharp feature (as RemeshOptions::feature_angle_deg). Default 40.
  double feature_angle_deg = 40;
  /// Before merging, join pentagons (quads with a T-junction on a side) in
  /// pairs by strips: the stopped line is carried on from the T-junction
  /// straight through the quads beyond to another pentagon (entered across
  /// from its own T-junction) or to the boundary, with a new vertex (on the
  /// input surface) on each edge it crosses, so all the strip's faces split
  /// into quads. Default true.
  bool strips = true;
  /// Longest strip, in quads crossed between its ends. A strip carries a
  /// stopped line on along a row of quads, straight; longer ones are as good
  /// and only cost a vertex per quad. Default 24.
  std::size_t max_strip_quads = 24;
  /// A quad whose smallest corner sine (its scaled Jacobian against its own
  /// vector-area normal) is below this is "poor": two good triangles are
  /// preferred to it, a poor quad to an invalid triangle. 0.3 is a corner
  /// under 17.5 degrees or over 162.5 degrees. Original quads below it are
  /// re-split too (a quad with a straight corner is a triangle in disguise).
  /// Default 0.3.
  double min_quad_sine = 0.3;
  /// A face with a corner sine at or below this is degenerate (collinear or
  /// coincident corners; 1e-3 is within 0.06 degrees of 0 or 180) and is
  /// never created. Default 1e-3.
  double degenerate_sine = 1e-3;
  /// A new face's normal (Newell's method) must be within this many degrees
  /// of the mean input normal at its corners. 90 only rejects faces facing
  /// backwards; smaller values also reject faces standing edge-on to the
  /// surface (four corners on a curve across a crease form a fine planar
  /// quad perpendicular to the surface). Default 60.
  double max_normal_angle_deg = 60;
  /// A quad or triangle with a corner of at least this many degrees at a
  /// straight vertex (an end of a stopped line) is poor, and that corner costs
  /// `straight_penalty` extra in any piece, so such a vertex becomes a proper
  /// corner by cutting from it. Default 150.
  double straight_angle_deg = 150;
  /// Extra cost of such a corner, in units of a whole bad quad. Default 1.
  double straight_penalty = 1;
  /// A polygon of more than four sides every split of which has a
  /// degenerate piece (its own corners coincide or are collinear) is split
  /// anyway with the fewest such pieces (false: the output is conforming,
  /// the defect is carried on and counted in stats.degenerate_out), or kept
  /// as it is (true: stats.unsplit_polygons, a non-conforming output the
  /// caller must reject). Default false.
  bool keep_unsplittable = false;
  /// Polygons with more sides than this are triangulated by plain ear
  /// clipping instead of the O(n^4) optimal split. Default 64.
  std::size_t max_polygon_size = 64;
};

struct ConformStats {
  /// Groups merged before splitting: two faces that would split with a
  /// triangle, and the faces between them.
  std::size_t merged_groups = 0;
  std::size_t merged_faces = 0;     ///< faces in those groups
  std::size_t ungrouped = 0;        ///< groups given up at the final split (no gain there any more)
  std::size_t strips = 0;           ///< strips from a pentagon to another one or to the boundary
  std::size_t boundary_strips = 0;  ///< of those, strips ending on the boundary (each adds a boundary vertex)
  std::size_t added_vertices = 0;   ///< vertices added where strips cross edges
  std::size_t split_polygons = 0;   ///< input faces (or merged groups) replaced by several faces
  std::size_t split_quads = 0;      ///< of those, original poor quads split into two triangles
  std::size_t ear_clipped = 0;      ///< polygons beyond max_polygon_size, ear clipped
  /// Polygons whose corners' input normals disagree so much (a polygon
  /// wrapped around a part thinner than the spacing) that no split agrees
  /// with them; split against the polygon's own normal instead.
  std::size_t fallback_splits = 0;
  /// Polygons with more than four sides for which even that fails, split
  /// with the fewest misaligned (then degenerate, see keep_unsplittable)
  /// pieces, counted in inverted_out and degenerate_out: such a polygon is
  /// broken already.
  std::size_t forced_splits = 0;
  /// Faces made by fallback and forced splits: the only new faces that may
  /// disagree with the input normal.
  std::size_t fallback_faces = 0;
  /// Faces left as they were because every way to split them is invalid:
  /// quads whose triangles would be degenerate or misaligned, and (with
  /// keep_unsplittable, or when every chord is an edge already) polygons of
  /// more than four sides, which make the output non-conforming.
  std::size_t unsplit_polygons = 0;
  std::size_t triangles_out = 0, quads_out = 0;
  std::size_t other_out = 0;       ///< output faces with more than four sides (0 unless unsplit_polygons > 0)
  std::size_t poor_quads_out = 0;  ///< output quads below min_quad_sine
  std::size_t inverted_out = 0;    ///< output faces whose normal disagrees with the input normal
  std::size_t degenerate_out = 0;  ///< output faces at or below degenerate_sine
  /// Output corners at straight vertices with an angle >= straight_angle_deg
  /// (a straight vertex that is still no proper corner of some face).
  std::size_t straight_corners_out = 0;
  double quad_fraction() const {
    const std::size_t n = triangles_out + quads_out + other_out;
    return n ? double(quads_out) / double(n) : 0.0;
  }
};

struct ConformResult {
  PolyMesh mesh;  ///< the input vertices, then stats.added_vertices new ones; triangles and quads, CCW
  /// The input's surface points, then one for each added vertex.
  std::vector<SurfacePoint> vertex_points;
  ConformStats stats;
};

/// Turns the non-conforming extracted mesh (paper 6.2) into a conforming one
/// made of quads and triangles. No vertex moves; new ones are added only
/// where strips cross edges, each with its point on `input`.
/// `mesh` is remesh()'s output (model coordinates, faces CCW about the input
/// normal, manifold); `vertex_points` (#V) places each vertex on `input`;
/// `straight_vertices` (#V, or empty) flags ends of stopped lines.
/// Every new face is non-degenerate and has a normal (Newell) within
/// max_normal_angle_deg of the input normal at its corners, except the
/// stats.fallback_faces cut from polygons that were broken already; V - E + F
/// of each component, manifoldness, orientation and boundary loops are kept
/// (a strip ending on the boundary adds a vertex to it).
/// O(F) splits of bounded size, O(F log F) overall.
/// Throws InputError when the array sizes do not match the mesh or a face
/// refers to a missing vertex, OptionError for options out of range,
/// InternalError for a surface point that is not on `input`.
ConformResult make_conforming(const TriMesh& input, const PolyMesh& mesh,
                              const std::vector<SurfacePoint>& vertex_points,
                              const std::vector<char>& straight_vertices, const ConformOptions& options = {});

/// Only the strips of make_conforming, for a mesh that stays quad-dominant:
/// each pair of pentagons whose stopped lines can be carried on to each other
/// (or a pentagon whose line reaches the boundary) through free quads is
/// joined, the strip's faces split along the line into quads; every other
/// face is kept as it is (T-junctions that cannot be paired stay). Same
/// guarantees as make_conforming for the faces it makes; stats count the
/// strips and the output faces (other_out: the faces beyond four sides left).
/// With `straight_out`, the straight-vertex flags of the result (the joined
/// line ends cleared, the new vertices 0).
ConformResult join_t_junctions(const TriMesh& input, const PolyMesh& mesh, const std::vector<SurfacePoint>& vertex_points,
                               const std::vector<char>& straight_vertices, const ConformOptions& options = {},
                               std::vector<char>* straight_out = nullptr);

/// An all-triangle copy of `mesh` (same vertices, same orientation): each
/// quad is split along its shorter diagonal (the other one if the shorter is
/// already an edge of the mesh, which would make it non-manifold), each
/// larger polygon by ear clipping (triangulate_polygon). Throws InputError on
/// a broken mesh (see PolyMesh::validate).
PolyMesh triangulate_faces(const PolyMesh& mesh);

}  // namespace hquad
