#pragma once
// Sharp features of the input (paper section 5.4): edges whose dihedral angle
// exceeds a threshold, organised as a skeleton of chains between corners and
// darts, plus closed loops. Boundary edges are features too, but they are
// drawn by the boundary loops of the output already, so they are kept apart
// (they still make corners where interior feature chains meet a boundary).
#include <vector>

#include "hquad/mesh/tri_mesh.h"

namespace hquad {

struct FeatureOptions {
  /// An interior edge is a feature when the angle between the normals of its
  /// two faces exceeds this many degrees. Default 40.
  double angle_deg = 40.0;
  /// Chains shorter than this (model units) are noise and dropped; a chain
  /// between two corners is kept whatever its length, since it separates
  /// features that are kept. 0 keeps every chain. Default 0 (the remesher
  /// sets a few h).
  double min_chain_length = 0.0;
};

struct FeatureChain {
  /// Input vertices along the chain; consecutive ones share a feature edge.
  /// An open chain runs between two ends, each a corner or a dart (a vertex
  /// with one feature edge); every vertex strictly inside has exactly two
  /// feature edges. An open chain that leaves a corner and comes back to it
  /// lists that corner first and last. A closed chain (a loop through
  /// degree-2 vertices only) starts at its smallest vertex id and does not
  /// repeat it; its last vertex connects back to the first.
  std::vector<Index> vertices;
  bool closed = false;
  double length = 0.0;  ///< sum of the edge lengths, in mesh units
};

struct FeatureSkeleton {
  /// 1 for each halfedge (both of an interior edge) on a kept interior feature chain.
  std::vector<char> feature_halfedge;
  /// Kept interior chains (boundary edges are not part of any chain): first
  /// the open ones, by the id of the corner or dart they are traced from, then
  /// the closed ones by smallest vertex id. Deterministic for a given mesh.
  std::vector<FeatureChain> chains;
  /// Vertices where three or more feature edges meet (boundary edges count)
  /// and at least one of them is on a kept chain: junctions of chains and
  /// vertices where a kept chain meets the boundary. A boundary vertex no
  /// chain reaches is not a corner, nor is a dart. Sorted, unique.
  std::vector<Index> corners;
  /// For each vertex, kInvalid or the index of a kept chain it lies on (any one
  /// of them at a corner).
  std::vector<Index> vertex_chain;
  /// Number of interior feature edges tagged by the angle test, and how many
  /// of them were dropped with short chains.
  std::size_t tagged_edges = 0, dropped_edges = 0;
};

/// Tags feature edges and builds the skeleton. Zero-area faces never make a
/// feature (their normal is undefined). Short chains are dropped repeatedly
/// until none is left: a dropped chain can leave a former corner with two
/// chains (they become one) or with one (it becomes a dart chain, which may be
/// short in turn). O(edges) plus a sort over the chain ends.
/// Throws OptionError when angle_deg is not in [0, 180) or min_chain_length
/// is negative or not finite.
FeatureSkeleton detect_features(const TriMesh& mesh, const FeatureOptions& options = {});

}  // namespace hquad
