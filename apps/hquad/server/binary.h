#pragma once
// The viewer's binary arrays (docs/SERVER.md): little-endian uint32 and
// float32 packed one after the other, so a 35k-vertex mesh is a few hundred
// kilobytes the page maps straight into typed arrays, not a JSON number list.
#include <string>
#include <vector>

#include "hquad/api/load.h"
#include "hquad/mesh/poly_mesh.h"
#include "hquad/remesh.h"

namespace hquad_cli::server {

/// uint32 nv, uint32 nt, float32[3 nv] positions (model units), uint32[3 nt]
/// triangles, uint32[nv] input vertex of each prepared vertex.
std::string encode_prepared_mesh(const hquad::api::LoadedMesh& mesh);

/// float32[n]: one value per entry.
std::string encode_values(const std::vector<double>& values);

/// uint32 nv, uint32 nf, float32[3 nv], uint32[nf] face sizes, uint32[sum]
/// face vertex indices.
std::string encode_poly_mesh(const hquad::PolyMesh& mesh);

/// uint32 nlines, then per line uint32 family, uint32 npoints,
/// float32[3 npoints].
std::string encode_lines(const std::vector<hquad::TracedLine>& lines);

}  // namespace hquad_cli::server
