#pragma once
// Union-find over index arrays (parent[i] == i at a root), with path halving.
// Uniting by the smaller index keeps every root the smallest member of its
// group, so results do not depend on the order of the unions.
#include <vector>

#include "hquad/types.h"

namespace hquad {

inline Index find_root(std::vector<Index>& parent, Index i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

inline void unite(std::vector<Index>& parent, Index a, Index b) {
  a = find_root(parent, a);
  b = find_root(parent, b);
  if (a == b) return;
  if (a < b)
    parent[b] = a;
  else
    parent[a] = b;
}

}  // namespace hquad
