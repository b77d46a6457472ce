#include "hquad/mesh/poly_mesh.h"

#include <string>

#include "hquad/errors.h"

namespace hquad {

void PolyMesh::validate() const {
  if (face_start.empty() || face_start.front() != 0 || face_start.back() != face_vertices.size())
    throw InternalError("polygon mesh: face offsets do not match the index array");
  for (std::size_t f = 0; f < num_faces(); ++f) {
    if (face_start[f + 1] < face_start[f] + 3)
      throw InputError("face " + std::to_string(f) + " has fewer than 3 vertices");
    for (Index i = face_start[f]; i < face_start[f + 1]; ++i)
      if (face_vertices[i] >= positions.size())
        throw InputError("face " + std::to_string(f) + " refers to vertex " +
                         std::to_string(face_vertices[i]) + " but there are only " +
                         std::to_string(positions.size()) + " vertices");
  }
}

}  // namespace hquad
