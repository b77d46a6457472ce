#include "hquad/field/resolve_constraints.h"

#include <sstream>
#include <string>

#include "hquad/errors.h"
#include "hquad/mesh/closest_point.h"
#include "hquad/mesh/edge_paths.h"

namespace hquad {

namespace {

struct Collector {
  const PreparedMesh& pm;
  const ResolveOptions& options;
  std::vector<double> value;        // per mesh vertex, NaN = free
  std::vector<std::string> source;  // which item set it

  Index vertex_from_index(std::size_t input_vertex, const std::string& item) const {
    if (input_vertex >= pm.input_to_mesh.size())
      throw ConstraintError(item + ": vertex " + std::to_string(input_vertex) + " does not exist (the input has " +
                            std::to_string(pm.input_to_mesh.size()) + " vertices, numbered from 0)");
    const Index v = pm.input_to_mesh[input_vertex];
    if (v == kInvalid)
      throw ConstraintError(item + ": vertex " + std::to_string(input_vertex) +
                            " belongs to no face (it was dropped as unreferenced)");
    return v;
  }

  Index vertex_from_position(const Vec3& model_position, const std::string& item) const {
    const Vec3 p = model_position - pm.mesh.origin();
    const ClosestPoint cp = closest_point(pm.mesh, p);
    const double limit = options.max_distance * pm.mesh.bbox_diagonal();
    if (!(cp.distance <= limit)) {
      std::ostringstream s;
      s << item << ": position (" << model_position.x() << ", " << model_position.y() << ", " << model_position.z()
        << ") is " << cp.distance << " from the surface, more than " << options.max_distance * 100
        << "% of the model's size";
      throw ConstraintError(s.str());
    }
    return cp.nearest_vertex;
  }

  void set(Index v, double x, const std::string& item) {
    if (value[v] == value[v] && value[v] != x)
      throw ConstraintError(item + ": mesh vertex " + std::to_string(v) + " (input vertex " +
                            std::to_string(pm.mesh_to_input[v]) + ") already has the value " +
                            std::to_string(value[v]) + " from " + source[v] + "; it cannot also be " +
                            std::to_string(x));
    value[v] = x;
    source[v] = item;
  }

  void add_curve(const CurveConstraint& c, const std::string& item, bool loop) {
    std::vector<Index> ends;
    for (std::size_t i = 0; i < c.vertices.size(); ++i)
      ends.push_back(vertex_from_index(c.vertices[i], item + ".vertices[" + std::to_string(i) + "]"));
    for (std::size_t i = 0; i < c.positions.size(); ++i)
      ends.push_back(vertex_from_position(c.positions[i], item + ".positions[" + std::to_string(i) + "]"));
    const double x = c.value.resolve();
    std::vector<Index> all{ends.front()};
    const std::size_t legs = loop ? ends.size() : ends.size() - 1;
    for (std::size_t i = 0; i < legs; ++i) {
      const Index a = ends[i], b = ends[(i + 1) % ends.size()];
      if (a == b) continue;
      const std::vector<Index> path = shortest_edge_path(pm.mesh, a, b);
      if (path.empty())
        throw ConstraintError(item + ": its points " + std::to_string(i) + " and " +
                              std::to_string((i + 1) % ends.size()) + " lie on different connected components" +
                              (loop ? ", so the loop cannot be closed" : ", so they cannot be joined"));
      all.insert(all.end(), path.begin() + 1, path.end());
    }
    if (loop) {
      std::vector<Index> distinct = all;
      std::sort(distinct.begin(), distinct.end());
      distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
      if (distinct.size() < 3)
        throw ConstraintError(item + ": the loop encloses nothing (its points snap to fewer than 3 distinct vertices)");
    }
    for (Index v : all) set(v, x, item);
  }
};

}  // namespace

VertexConstraints resolve_constraints(const ConstraintSpec& spec, const PreparedMesh& pm,
                                      const ResolveOptions& options) {
  Collector c{pm, options, std::vector<double>(pm.mesh.num_vertices(), std::nan("")),
              std::vector<std::string>(pm.mesh.num_vertices())};
  for (std::size_t i = 0; i < spec.points.size(); ++i) {
    const std::string item = "points[" + std::to_string(i) + "]";
    const PointConstraint& p = spec.points[i];
    const Index v = p.vertex ? c.vertex_from_index(*p.vertex, item) : c.vertex_from_position(*p.position, item);
    c.set(v, p.value.resolve(), item);
  }
  for (std::size_t i = 0; i < spec.curves.size(); ++i)
    c.add_curve(spec.curves[i], "curves[" + std::to_string(i) + "]", false);
  for (std::size_t i = 0; i < spec.loops.size(); ++i)
    c.add_curve(spec.loops[i], "loops[" + std::to_string(i) + "]", true);
  VertexConstraints out;
  for (Index v = 0; v < pm.mesh.num_vertices(); ++v)
    if (c.value[v] == c.value[v]) {
      out.vertices.push_back(v);
      out.values.push_back(c.value[v]);
    }
  return out;
}

VertexConstraints diameter_constraints(const TriMesh& mesh) {
  VertexConstraints out;
  std::vector<char> done(mesh.num_components(), 0);
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    const Index c = mesh.vertex_component(v);
    if (c == kInvalid || done[c]) continue;
    done[c] = 1;
    const auto [a, b] = approximate_diameter(mesh, v);
    out.vertices.push_back(a);
    out.values.push_back(0.0);
    if (b != a) {
      out.vertices.push_back(b);
      out.values.push_back(1.0);
    }
  }
  return out;
}

}  // namespace hquad
