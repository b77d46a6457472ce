#include "hquad/extract/flow_graph.h"

#include "hquad/extract/flow_graph_internal.h"

namespace hquad::flow_graph_internal {

GraphBuilder::GraphBuilder(const TriMesh& m, const VertexData<double>& u, const FaceData<Vec3>& g2,
                           const FlowNet& net, const CriticalSeeds& crit, const VertexData<double>& h,
                           const ExtractOptions& opt, const FeatureSkeleton* features)
    : m_(m), u_(u), g2_(g2), net_(net), h_(h), opt_(opt), feat_(features), angles_(m) {
  critical_.assign(m.num_vertices(), 0);
  for (Index v : crit.minima) critical_[v] = 1;
  for (Index v : crit.maxima) critical_[v] = 1;
  for (Index v : crit.saddles) critical_[v] = 2;
  flat_id_.assign(m.num_vertices(), kInvalid);
  for (Index s = 0; s < crit.flat_extrema.size(); ++s)
    for (Index v : crit.flat_extrema[s]) flat_id_[v] = s;
  flat_sets_ = crit.flat_extrema;
  loop_of_he_.assign(m.num_halfedges(), kInvalid);
  index_in_loop_.assign(m.num_halfedges(), kInvalid);
  for (Index l = 0; l < m.boundary_loops().size(); ++l)
    for (Index k = 0; k < m.boundary_loops()[l].size(); ++k) {
      loop_of_he_[m.boundary_loops()[l][k]] = l;
      index_in_loop_[m.boundary_loops()[l][k]] = k;
    }
  loop_nodes_.resize(m.boundary_loops().size());
  rim_darts_.resize(m.boundary_loops().size());
  flat_nodes_.resize(flat_sets_.size());
  order_flat_sets();
  if (feat_) index_features();
}

ExtractResult GraphBuilder::build() {
  ExtractResult r;
  add_crossings();
  if (feat_) add_feature_nodes();
  add_line_ends();
  add_line_edges();
  add_boundary_edges();
  add_flat_edges();
  if (feat_) add_feature_edges();
  check_twins("building");
  if (feat_) {
    contract_near_features(r.stats);
    check_twins("feature contraction");
  }
  cleanup(r.stats);
  if (feat_) drop_detached_parts(r.stats);
  check_twins("clean-up");
  trace_faces(r);
  return r;
}

}  // namespace hquad::flow_graph_internal

namespace hquad {

ExtractResult extract_mesh(const TriMesh& mesh, const VertexData<double>& u, const FaceData<Vec3>& g2,
                           const FlowNet& net, const CriticalSeeds& critical, const VertexData<double>& h,
                           const ExtractOptions& options, const FeatureSkeleton* features) {
  flow_graph_internal::GraphBuilder b(mesh, u, g2, net, critical, h, options, features);
  return b.build();
}

}  // namespace hquad
