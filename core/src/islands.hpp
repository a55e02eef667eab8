#pragma once
// Islands: bodies linked, directly or through others, by this step's contacts. Islands share no
// body, so the contact solver and the overlap projection each sweep one island to its own
// convergence. Both find them with this union-find over a `parent` array (parent[i] == i for a
// root), with path halving.
#include <cstddef>
#include <vector>

namespace rodbead {

inline int find_root(std::vector<int>& parent, int i) {
  while (parent[std::size_t(i)] != i)
    i = parent[std::size_t(i)] = parent[std::size_t(parent[std::size_t(i)])];
  return i;
}

// Joins the islands of i and j (j's root under i's).
inline void join_islands(std::vector<int>& parent, int i, int j) {
  parent[std::size_t(find_root(parent, j))] = find_root(parent, i);
}

} // namespace rodbead
