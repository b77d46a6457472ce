#include "hquad/api/load.h"

#include <cmath>

#include "hquad/api/report.h"
#include "hquad/errors.h"
#include "hquad/io/read_mesh.h"

namespace hquad::api {
namespace {

LoadedMesh prepare(std::string source, PolyMesh input, const LoadOptions& options, const Progress& progress,
                   StageClock& clock) {
  LoadedMesh l;
  l.source = std::move(source);
  l.input = std::move(input);
  l.read_seconds = clock.lap();
  progress.report_stage("read", l.read_seconds,
                        std::to_string(l.input.num_vertices()) + " vertices, " +
                            std::to_string(l.input.num_faces()) + " faces");
  PrepareOptions po;
  po.weld_tolerance = options.weld;
  po.strict = options.strict;
  l.prepared = prepare_mesh(l.input, po);
  l.prepare_seconds = clock.lap();
  progress.report_stage("prepare", l.prepare_seconds, repairs_summary(l.prepared.repairs));
  return l;
}

}  // namespace

LoadedMesh load_mesh(const std::string& path, const LoadOptions& options, const Progress& progress) {
  StageClock clock;
  PolyMesh input = read_mesh(path);
  return prepare(path, std::move(input), options, progress, clock);
}

LoadedMesh load_mesh_from_buffer(std::string_view data, const std::string& name, const LoadOptions& options,
                                 const Progress& progress) {
  StageClock clock;
  PolyMesh input = read_mesh_from_buffer(data, format_from_path(name), name);
  return prepare(name, std::move(input), options, progress, clock);
}

PolyMesh mesh_from_arrays(const std::vector<double>& xyz, const std::vector<std::vector<Index>>& faces,
                          const std::string& name) {
  if (xyz.size() % 3 != 0)
    throw InputError(name + ": " + std::to_string(xyz.size()) +
                     " coordinates is not a whole number of vertices (3 per vertex)");
  PolyMesh m;
  const std::size_t nv = xyz.size() / 3;
  m.positions.reserve(nv);
  static const char* const kAxis[] = {"x", "y", "z"};
  for (std::size_t v = 0; v < nv; ++v) {
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(xyz[3 * v + k]))
        throw InputError(name + ": vertex " + std::to_string(v) + " has a NaN or infinite " + kAxis[k] +
                         " coordinate");
    m.positions.emplace_back(xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]);
  }
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const std::vector<Index>& face = faces[f];
    if (face.size() < 3)
      throw InputError(name + ": face " + std::to_string(f) + " has " + std::to_string(face.size()) +
                       " vertices; a face needs at least 3");
    for (Index v : face)
      if (v >= nv)
        throw InputError(name + ": face " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
                         " but there are only " + std::to_string(nv) + " vertices");
    m.add_face(face);
  }
  if (m.num_faces() == 0) throw InputError(name + ": the mesh has no faces");
  return m;
}

LoadedMesh load_mesh(const std::vector<double>& xyz, const std::vector<std::vector<Index>>& faces,
                     const std::string& name, const LoadOptions& options, const Progress& progress) {
  StageClock clock;
  PolyMesh input = mesh_from_arrays(xyz, faces, name);
  return prepare(name, std::move(input), options, progress, clock);
}

}  // namespace hquad::api
