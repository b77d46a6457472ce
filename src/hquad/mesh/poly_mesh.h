#pragma once
// A simple polygon mesh: positions plus faces stored as offsets into one
// index array. It is what readers return (before preparation) and what the
// remesher outputs; post-processing edits it.
#include <initializer_list>
#include <vector>

#include "hquad/types.h"

namespace hquad {

struct PolyMesh {
  std::vector<Vec3> positions;          ///< #V points, model units
  std::vector<Index> face_start{0};     ///< #F+1 offsets into face_vertices
  std::vector<Index> face_vertices;     ///< vertex indices of all faces, CCW

  std::size_t num_vertices() const { return positions.size(); }
  std::size_t num_faces() const { return face_start.size() - 1; }
  /// Number of corners of face f.
  Index face_size(std::size_t f) const { return face_start[f + 1] - face_start[f]; }
  /// Pointer to the first corner of face f (face_size(f) entries).
  const Index* face(std::size_t f) const { return face_vertices.data() + face_start[f]; }

  void add_face(const Index* v, std::size_t n) {
    face_vertices.insert(face_vertices.end(), v, v + n);
    face_start.push_back(static_cast<Index>(face_vertices.size()));
  }
  void add_face(std::initializer_list<Index> v) { add_face(v.begin(), v.size()); }
  void add_face(const std::vector<Index>& v) { add_face(v.data(), v.size()); }

  /// Throws InputError if an index is out of range or a face has < 3 corners.
  void validate() const;
};

}  // namespace hquad
