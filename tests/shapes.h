#pragma once
// Procedural test meshes: every unit test builds its input here, so tests
// never depend on files outside the repository.
#include <vector>

#include "hquad/mesh/poly_mesh.h"
#include "hquad/mesh/tri_mesh.h"

namespace hquad::shapes {

struct Shape {
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;
  TriMesh mesh() const { return TriMesh::build(positions, triangles); }
  PolyMesh poly() const;
  /// The positions as x, y, z of each vertex in turn, and the triangles as
  /// face lists: the arrays api::load_mesh (and the Python module) take.
  std::vector<double> xyz() const;
  std::vector<std::vector<Index>> face_lists() const;
};

/// Flat nx-by-ny grid over [0,w]x[0,h] at z = 0; `alternate` flips every other
/// cell's diagonal (a Delaunay-friendly pattern).
Shape grid(int nx, int ny, double w = 1.0, double h = 1.0, bool alternate = true);
/// Latitude-longitude sphere of radius r with single-vertex poles at z = -r (vertex 0) and z = +r (last vertex).
Shape uv_sphere(int n_lat, int n_lon, double r = 1.0);
/// Icosahedron subdivided `levels` times and projected to the unit sphere.
Shape icosphere(int levels);
/// Open cylinder around the z axis, z in [0, height]; ring k (0..n_along) holds vertices k*n_around .. +n_around-1.
Shape cylinder(int n_around, int n_along, double radius = 1.0, double height = 2.0);
/// Torus with major radius R (around z) and minor radius r; vertex (i, j) = i*n_minor + j,
/// i along the major circle, j along the minor one.
Shape torus(int n_major, int n_minor, double R = 2.0, double r = 0.7);
/// Closed surface of genus g: a 1-voxel-thick slab of (2g+1) x 3 voxels with g
/// holes, each voxel face split into sub x sub squares.
Shape slab_with_holes(int genus, int sub);
/// Closed cube [0,size]^3, each side an n x n grid of squares (two triangles
/// each). `noise` > 0 moves every vertex strictly inside a side along that
/// side's normal by up to noise times the cell size (deterministic for a seed),
/// so the sides get bumpy while the 12 edges stay straight and sharp.
Shape box(int n, double size = 1.0, double noise = 0.0, unsigned seed = 1);
/// Closed cylinder around the z axis, z in [0, height]: the side of
/// cylinder(n_around, n_along) (same vertex ids) plus flat caps of n_cap rings
/// each, so the two rims are sharp 90-degree creases and nothing else is.
Shape capped_cylinder(int n_around, int n_along, int n_cap, double radius = 1.0, double height = 2.0);
/// A segment in the plane, for ridge_sheet.
struct Segment2 {
  Vec2 a, b;
};
/// Flat nx-by-ny grid of unit cells (vertex (i, j) = j*(nx+1)+i at (i, j, 0),
/// diagonals alternating as in grid()) raised by a tent z = slope * max(0,
/// width - d) where d is the distance to the nearest segment. Ridges along
/// grid lines have a dihedral angle of 2*atan(slope), the foot of the tent
/// about atan(slope), and a ridge fades into a discretised cone at a free end.
/// Where two ridges meet at a right angle at a vertex with i + j even, the
/// valleys between them (acos(1 / (1 + slope^2))) run along cell diagonals,
/// so the junction is exactly piecewise linear.
Shape ridge_sheet(int nx, int ny, const std::vector<Segment2>& segments, double slope, double width);
/// Moves every vertex by a random offset of up to `amplitude` times the local
/// edge scale in each coordinate (deterministic for a seed).
Shape perturbed(Shape s, double amplitude, unsigned seed);
/// `s` with `holes` round holes of radius `radius` (a fraction of the
/// bounding-box diagonal) around vertices spread by farthest-point sampling
/// from vertex 0: the triangles whose centroid is inside are removed (the
/// vertices stay, unreferenced where a hole took all their triangles). The
/// same cut as scripts/cut_holes.py.
Shape with_holes(Shape s, int holes, double radius);
/// The tetrahedron on the origin and the three unit points, faces outwards.
Shape tetrahedron();
/// Appends `b`, scaled per coordinate by `scale` and moved by `offset`, to
/// `a` as a component of its own.
void append(Shape& a, const Shape& b, const Vec3& offset, const Vec3& scale);

}  // namespace hquad::shapes
