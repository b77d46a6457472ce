#include "hquad/postprocess/conforming.h"

#include "hquad/postprocess/conforming_internal.h"

#include <vector>

#include "hquad/mesh/triangulate_polygon.h"

namespace hquad {

using conforming_internal::EdgeSet;

PolyMesh triangulate_faces(const PolyMesh& mesh) {
  mesh.validate();
  PolyMesh out;
  out.positions = mesh.positions;
  EdgeSet edges(mesh);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Index n = mesh.face_size(f);
    const Index* v = mesh.face(f);
    if (n == 3) {
      out.add_face(v, 3);
    } else if (n == 4) {
      const std::vector<Vec3>& p = mesh.positions;
      bool use02 = (p[v[2]] - p[v[0]]).squaredNorm() <= (p[v[3]] - p[v[1]]).squaredNorm();
      // An existing edge as diagonal would be shared by four faces.
      if (use02 && edges.has(v[0], v[2]) && !edges.has(v[1], v[3]))
        use02 = false;
      else if (!use02 && edges.has(v[1], v[3]) && !edges.has(v[0], v[2]))
        use02 = true;
      if (use02) {
        out.add_face({v[0], v[1], v[2]});
        out.add_face({v[0], v[2], v[3]});
        edges.insert(v[0], v[2]);
      } else {
        out.add_face({v[1], v[2], v[3]});
        out.add_face({v[1], v[3], v[0]});
        edges.insert(v[1], v[3]);
      }
    } else {
      for (const Triangle& t : triangulate_polygon(mesh.positions, v, n)) {
        out.add_face({t[0], t[1], t[2]});
        edges.insert_face(t.data(), 3);
      }
    }
  }
  return out;
}

}  // namespace hquad
