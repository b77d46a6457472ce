#include "hquad/spacing/spacing_field.h"

#include "hquad/mesh/edge_paths.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "hquad/errors.h"

namespace hquad {

namespace {

constexpr Index kGrain = 2048;  // see curvature.cpp

// Coherence of the incident face directions (length of the mean of their unit
// vectors, after tangent projection) above which the vertex direction is
// trusted fully, and below which it is ignored. 0.9 means the directions lie
// within about +-25 degrees of each other (a smooth field on a reasonable
// mesh is well above it: 0.99+ on the test shapes); 0.5 means they fan out over
// about +-60 degrees or more, which only happens on the ring of a critical
// point, where "the curvature along g" has no single direction.
constexpr double kCoherenceFull = 0.9;
constexpr double kCoherenceNone = 0.5;

// Weight of the Laplacian in one smoothing step: 0.5 halves the
// highest-frequency oscillation each step without overshooting (any weight
// in (0, 1] keeps the values in the range of their neighbours).
constexpr double kSmoothingWeight = 0.5;

double smoothstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

void check_options(const SpacingOptions& o) {
  auto fail = [](const std::string& what) { throw OptionError("spacing: " + what); };
  if (!std::isfinite(o.h) || !(o.h > 0.0)) fail("h must be finite and > 0 (got " + std::to_string(o.h) + ")");
  if (!std::isfinite(o.alpha) || o.alpha < 0.0)
    fail("alpha must be finite and >= 0 (got " + std::to_string(o.alpha) + ")");
  if (o.smoothing_steps < 0) fail("smoothing_steps must be >= 0 (got " + std::to_string(o.smoothing_steps) + ")");
  if (!std::isfinite(o.critical_factor) || !(o.critical_factor > 0.0))
    fail("critical_factor must be finite and > 0 (got " + std::to_string(o.critical_factor) + ")");
  if (!std::isfinite(o.critical_radius) || o.critical_radius < 0.0)
    fail("critical_radius must be finite and >= 0 (got " + std::to_string(o.critical_radius) + ")");
}

// Calls f(w) for every neighbour w of v (a boundary vertex's last neighbour is
// reached only through the incoming boundary halfedge).
// Edge-graph distance from the nearest source, computed only up to `radius`
// (infinity beyond it): the blend needs nothing farther, and a bounded search
// costs O(vertices within the radius) instead of O(V log V).
VertexData<double> bounded_distances(const TriMesh& mesh, const std::vector<Index>& sources, double radius) {
  return edge_distances(mesh, sources, kInvalid, nullptr, radius);
}

// Unit tangent direction of a per-face field at vertex v (area-weighted mean
// of unit face directions, projected into the tangent plane of n) and its
// coherence in [0, 1] (the projected mean's length; 0 when undefined).
std::pair<Vec3, double> vertex_direction(const TriMesh& mesh, const FaceData<double>& face_area,
                                         const FaceData<Vec3>& g, Index v, const Vec3& n) {
  Vec3 sum = Vec3::Zero();
  double wsum = 0.0;
  mesh.for_each_outgoing(v, [&](Index h) {
    const Index f = TriMesh::face_of(h);
    const double len = g[f].norm();
    if (!(len > 0.0) || !std::isfinite(len)) return;
    const double area = face_area[f];
    if (!(area > 0.0)) return;
    sum += area * g[f] / len;
    wsum += area;
  });
  if (!(wsum > 0.0) || n == Vec3::Zero()) return {Vec3::Zero(), 0.0};
  Vec3 mean = sum / wsum;
  mean -= mean.dot(n) * n;
  const double c = mean.norm();
  if (!(c > 0.0) || !std::isfinite(c)) return {Vec3::Zero(), 0.0};
  return {mean / c, std::min(c, 1.0)};
}

}  // namespace

SpacingField compute_spacing(const TriMesh& mesh, const FaceData<Vec3>& g1, const FaceData<Vec3>& g2,
                             const std::vector<Index>& critical_vertices, const SpacingOptions& options) {
  check_options(options);
  if (options.alpha == 0.0) return compute_spacing(mesh, CurvatureField{}, g1, g2, critical_vertices, options);
  return compute_spacing(mesh, estimate_curvature(mesh), g1, g2, critical_vertices, options);
}

DirectionalCurvature directional_curvature(const TriMesh& mesh, const CurvatureField& curvature,
                                           const FaceData<Vec3>& g1, const FaceData<Vec3>& g2, int smoothing_steps) {
  const Index nv = mesh.num_vertices();
  HQUAD_ASSERT(g1.size() == mesh.num_faces() && g2.size() == mesh.num_faces(),
               "compute_spacing: g1 and g2 need one vector per face");
  HQUAD_ASSERT(curvature.tensor.size() == nv && curvature.normal.size() == nv,
               "compute_spacing: curvature needs one tensor and normal per vertex");
  if (smoothing_steps < 0) throw OptionError("spacing: smoothing_steps must be >= 0 (got " + std::to_string(smoothing_steps) + ")");

  // Dimensionless |normal curvature| along g1 (k1) and g2 (k2) per vertex.
  DirectionalCurvature out;
  VertexData<double>& k1 = out.k1;
  VertexData<double>& k2 = out.k2;
  k1.assign(nv, 0.0);
  k2.assign(nv, 0.0);
  const double diag = mesh.bbox_diagonal();
  FaceData<double> face_area(mesh.num_faces());
  tbb::parallel_for(tbb::blocked_range<Index>(0, mesh.num_faces(), kGrain), [&](const tbb::blocked_range<Index>& r) {
    for (Index f = r.begin(); f != r.end(); ++f) face_area[f] = mesh.face_area(f);
  });
  tbb::parallel_for(tbb::blocked_range<Index>(0, nv, kGrain), [&](const tbb::blocked_range<Index>& r) {
    for (Index v = r.begin(); v != r.end(); ++v) {
      const Eigen::Matrix3d& S = curvature.tensor[v];
      const Vec3& n = curvature.normal[v];
      // RMS of the principal curvatures: the value used where no direction is defined.
      const double k_iso = std::sqrt(0.5 * S.squaredNorm());
      auto along = [&](const FaceData<Vec3>& g) {
        const auto [d, coherence] = vertex_direction(mesh, face_area, g, v, n);
        const double beta = smoothstep((coherence - kCoherenceNone) / (kCoherenceFull - kCoherenceNone));
        const double k_dir = beta > 0.0 ? std::abs(d.dot(S * d)) : 0.0;
        const double k = beta * k_dir + (1.0 - beta) * k_iso;
        return std::isfinite(k) ? k * diag : 0.0;
      };
      k1[v] = along(g1);
      k2[v] = along(g2);
    }
  });

  // Laplacian smoothing of the curvature values (paper: "a few Laplacian
  // smoothing steps ... to remove high-frequency variations"), Jacobi-style
  // so the result does not depend on the order or the thread count.
  VertexData<double> t1(nv), t2(nv);
  for (int step = 0; step < smoothing_steps; ++step) {
    tbb::parallel_for(tbb::blocked_range<Index>(0, nv, kGrain), [&](const tbb::blocked_range<Index>& r) {
      for (Index v = r.begin(); v != r.end(); ++v) {
        double s1 = 0.0, s2 = 0.0;
        Index count = 0;
        mesh.for_each_neighbour(v, [&](Index w) {
          s1 += k1[w];
          s2 += k2[w];
          ++count;
        });
        if (count == 0) {
          t1[v] = k1[v];
          t2[v] = k2[v];
        } else {
          t1[v] = k1[v] + kSmoothingWeight * (s1 / count - k1[v]);
          t2[v] = k2[v] + kSmoothingWeight * (s2 / count - k2[v]);
        }
      }
    });
    k1.swap(t1);
    k2.swap(t2);
  }
  return out;
}

SpacingField compute_spacing(const TriMesh& mesh, const CurvatureField& curvature, const FaceData<Vec3>& g1,
                             const FaceData<Vec3>& g2, const std::vector<Index>& critical_vertices,
                             const SpacingOptions& options) {
  check_options(options);
  HQUAD_ASSERT(g1.size() == mesh.num_faces() && g2.size() == mesh.num_faces(),
               "compute_spacing: g1 and g2 need one vector per face");
  if (options.alpha == 0.0) return compute_spacing(mesh, DirectionalCurvature{}, critical_vertices, options);
  return compute_spacing(mesh, directional_curvature(mesh, curvature, g1, g2, options.smoothing_steps),
                         critical_vertices, options);
}

SpacingField compute_spacing(const TriMesh& mesh, const DirectionalCurvature& curvature,
                             const std::vector<Index>& critical_vertices, const SpacingOptions& options) {
  check_options(options);
  const Index nv = mesh.num_vertices();
  for (Index v : critical_vertices) HQUAD_ASSERT(v < nv, "compute_spacing: critical vertex out of range");
  const bool curved = options.alpha > 0.0;
  HQUAD_ASSERT(!curved || (curvature.k1.size() == nv && curvature.k2.size() == nv),
               "compute_spacing: the directional curvature needs one k1 and k2 per vertex");
  // Without curvature both are 0 (h1 = h2 = h away from critical points).
  const VertexData<double> zero = curved ? VertexData<double>() : VertexData<double>(nv, 0.0);
  const VertexData<double>& k1 = curved ? curvature.k1 : zero;
  const VertexData<double>& k2 = curved ? curvature.k2 : zero;

  // Critical-point factor: critical_factor at distance 0, smoothstep back to 1
  // at critical_radius * h.
  const double radius = options.critical_radius * options.h;
  const VertexData<double> dist = critical_vertices.empty() || options.critical_factor == 1.0
                                      ? VertexData<double>()
                                      : bounded_distances(mesh, critical_vertices, radius);

  SpacingField out;
  out.h1.resize(nv);
  out.h2.resize(nv);
  const double h = options.h, alpha = options.alpha, c = options.critical_factor;
  tbb::parallel_for(tbb::blocked_range<Index>(0, nv, kGrain), [&](const tbb::blocked_range<Index>& r) {
    for (Index v = r.begin(); v != r.end(); ++v) {
      double factor = 1.0;
      if (!dist.empty() && dist[v] < std::numeric_limits<double>::infinity())
        factor = radius > 0.0 ? c + (1.0 - c) * smoothstep(dist[v] / radius) : c;
      out.h1[v] = factor * h / (1.0 + alpha * std::log10(1.0 + k2[v]));
      out.h2[v] = factor * h / (1.0 + alpha * std::log10(1.0 + k1[v]));
    }
  });
  if (nv > 0) {
    const auto [min1, max1] = std::minmax_element(out.h1.begin(), out.h1.end());
    const auto [min2, max2] = std::minmax_element(out.h2.begin(), out.h2.end());
    out.min = std::min(*min1, *min2);
    out.max = std::max(*max1, *max2);
  }
  return out;
}

}  // namespace hquad
