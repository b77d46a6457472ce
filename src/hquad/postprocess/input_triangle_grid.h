#pragma once
// The input's triangles in a uniform grid, for the closest-triangle queries
// of the face repair's defect test (repair_faces.h).
#include <array>
#include <cstdint>
#include <vector>

#include "hquad/mesh/tri_mesh.h"

namespace hquad {

/// Input triangles registered in the cells (edge twice the mean input edge)
/// their bounding boxes reach. Cells are found by a 64-bit key of their
/// integer coordinates; cells whose keys collide share one list, and every
/// list holds its triangles in increasing order, so queries visit the same
/// triangles in the same order whatever the build. Flat arrays (an
/// open-addressing table of keys over one triangle array): building it on
/// a million-vertex input costs a fraction of what a map of vectors did.
class InputTriangleGrid {
 public:
  explicit InputTriangleGrid(const TriMesh& m);

  /// The input triangle closest to p (recentred coordinates), kInvalid on an
  /// empty mesh; `bound` is a distance within which some surface point is
  /// known to lie (0 when unknown). With `ties`, also every triangle as close
  /// as that one up to rounding (several when the closest point is a vertex
  /// or on an edge), in the order visited. Of triangles at exactly the same
  /// distance the first visited is returned: shells of cells around p's own
  /// cell, by increasing x, y, z offset, and a cell's triangles by index.
  Index closest(const Vec3& p, double bound, std::vector<Index>* ties = nullptr) const;

  double cell_size() const { return cell_; }
  /// The mesh whose triangles the grid holds (it keeps a reference).
  const TriMesh& mesh() const { return m_; }

 private:
  struct Range {
    std::uint32_t begin = 0, end = 0;
  };
  std::array<std::int64_t, 3> cell_of(const Vec3& p) const;
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z);
  // Slot of `k` in the table: its own or the empty one where it would go.
  std::size_t slot(std::uint64_t k) const;
  const Range* find(std::uint64_t k) const;
  void grow();

  const TriMesh& m_;
  double cell_ = 1;
  std::vector<std::uint64_t> keys_;   // per slot; meaningful where index_ is set
  std::vector<std::uint32_t> index_;  // per slot: the cell's entry in ranges_, kInvalid if empty
  std::vector<Range> ranges_;         // per cell: its triangles in tris_
  std::vector<Index> tris_;
  // Per triangle: a bounding sphere, so most triangles of a cell are ruled
  // out by one distance instead of a closest-point computation.
  struct Sphere {
    float x, y, z, r;
  };
  std::vector<Sphere> spheres_;
};

}  // namespace hquad
