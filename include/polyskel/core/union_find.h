// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Disjoint sets over the elements 0..n-1 (union-find), the one implementation the library uses.
///
/// The representative find() returns is always the smallest element of the set. It therefore
/// depends only on which sets exist, never on the order of the unite() calls nor on the shape of
/// the trees, so numbering schemes built on it are deterministic. (This is the same answer as the
/// classic "the smaller root wins" linking gives.) Internally the trees are joined by size and
/// find() compresses paths iteratively, so a sequence of m operations costs O(m α(n)).

#include <cstddef>
#include <numeric>
#include <utility>
#include <vector>

namespace polyskel {

class UnionFind {
 public:
  /// n singletons {0}, {1}, ..., {n-1}.
  explicit UnionFind(int n)
      : parent_(static_cast<std::size_t>(n)), size_(static_cast<std::size_t>(n), 1), smallest_(parent_.size()) {
    std::iota(parent_.begin(), parent_.end(), 0);
    std::iota(smallest_.begin(), smallest_.end(), 0);
  }

  /// Number of elements (not of sets).
  [[nodiscard]] int size() const { return static_cast<int>(parent_.size()); }

  /// The smallest element of the set holding x.
  int find(int x) { return smallest_[at(root(x))]; }

  /// Merges the sets of a and b; false when they were already one set.
  bool unite(int a, int b) {
    a = root(a);
    b = root(b);
    if (a == b) return false;
    if (size_[at(a)] < size_[at(b)]) std::swap(a, b);
    parent_[at(b)] = a;
    size_[at(a)] += size_[at(b)];
    if (smallest_[at(b)] < smallest_[at(a)]) smallest_[at(a)] = smallest_[at(b)];
    return true;
  }

 private:
  static std::size_t at(int x) { return static_cast<std::size_t>(x); }

  /// Tree root of x; every node on the way is then pointed at the root (no recursion).
  int root(int x) {
    int r = x;
    while (parent_[at(r)] != r) r = parent_[at(r)];
    while (parent_[at(x)] != r) x = std::exchange(parent_[at(x)], r);
    return r;
  }

  std::vector<int> parent_;
  std::vector<int> size_;      // tree size, meaningful at roots
  std::vector<int> smallest_;  // smallest element of the set, meaningful at roots
};

}  // namespace polyskel
