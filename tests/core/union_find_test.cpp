// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/core/union_find.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <utility>
#include <vector>

using polyskel::UnionFind;

TEST(UnionFind, SingletonsAreTheirOwnRepresentatives) {
  UnionFind sets(4);
  EXPECT_EQ(sets.size(), 4);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(sets.find(i), i);
}

TEST(UnionFind, UniteReportsWhetherTwoSetsMerged) {
  UnionFind sets(5);
  EXPECT_TRUE(sets.unite(0, 1));
  EXPECT_TRUE(sets.unite(3, 4));
  EXPECT_FALSE(sets.unite(1, 0));
  EXPECT_TRUE(sets.unite(1, 4));
  EXPECT_FALSE(sets.unite(0, 3));
  EXPECT_EQ(sets.find(4), sets.find(0));
  EXPECT_NE(sets.find(2), sets.find(0));
}

TEST(UnionFind, RepresentativeIsTheSmallestElementWhateverTheOrder) {
  // The same partition {0,2,5,7}, {1,3}, {4}, {6} built in two different orders.
  const std::vector<std::pair<int, int>> forward{{7, 5}, {5, 2}, {2, 0}, {3, 1}};
  const std::vector<std::pair<int, int>> backward{{0, 7}, {1, 3}, {2, 7}, {7, 5}, {5, 0}};
  for (const auto& pairs : {forward, backward}) {
    UnionFind sets(8);
    for (const auto& [a, b] : pairs) sets.unite(a, b);
    const std::vector<int> expected{0, 1, 0, 1, 4, 0, 6, 0};
    for (int i = 0; i < 8; ++i) EXPECT_EQ(sets.find(i), expected[static_cast<std::size_t>(i)]) << "element " << i;
  }
}

TEST(UnionFind, SameRepresentativesAsSmallerRootWinsLinking) {
  // The linking the call sites used before this class: the larger root is hung under the smaller.
  const int n = 200;
  std::vector<int> parent(n);
  for (int i = 0; i < n; ++i) parent[static_cast<std::size_t>(i)] = i;
  const auto root = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) x = parent[static_cast<std::size_t>(x)];
    return x;
  };
  UnionFind sets(n);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick(0, n - 1);
  for (int k = 0; k < 150; ++k) {
    const int a = pick(rng), b = pick(rng);
    const int ra = root(a), rb = root(b);
    if (ra != rb) parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
    EXPECT_EQ(sets.unite(a, b), ra != rb);
    for (int i = 0; i < n; ++i) ASSERT_EQ(sets.find(i), root(i)) << "after " << k + 1 << " unions, element " << i;
  }
}

TEST(UnionFind, LongChainNeedsNoRecursion) {
  const int n = 1 << 20;
  UnionFind sets(n);
  for (int i = n - 1; i > 0; --i) sets.unite(i, i - 1);
  EXPECT_EQ(sets.find(n - 1), 0);
  EXPECT_EQ(sets.find(n / 2), 0);
}
