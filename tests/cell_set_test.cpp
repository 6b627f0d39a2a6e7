// CellSet: the grid-cell set behind ObstacleMemory's sensed points.
#include "formsim/sensing/cell_set.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <set>

namespace formsim {
namespace {

TEST(CellSet, AKeyIsNewOnlyOnce) {
  CellSet set;
  EXPECT_TRUE(set.insert(7));
  EXPECT_FALSE(set.insert(7));
  EXPECT_TRUE(set.insert(-7));
  EXPECT_TRUE(set.insert(0));
  EXPECT_FALSE(set.insert(0));
  EXPECT_EQ(set.size(), 3u);
  EXPECT_TRUE(set.contains(-7));
  EXPECT_FALSE(set.contains(8));
}

// Grid keys as ObstacleMemory packs them, over a region much larger than the
// initial capacity (so the table grows many times), checked against std::set.
TEST(CellSet, AgreesWithAnOrderedSetThroughGrowth) {
  CellSet set(4);
  std::set<std::int64_t> reference;
  for (int round = 0; round < 2; ++round)
    for (long long kx = -60; kx < 60; kx += 1)
      for (long long ky = -40; ky < 40; ky += 3) {
        const long long key = (kx << 32) ^ (ky & 0xffffffffLL);
        EXPECT_EQ(set.insert(key), reference.insert(key).second) << kx << ", " << ky;
      }
  EXPECT_EQ(set.size(), reference.size());
  for (std::int64_t key : reference) EXPECT_TRUE(set.contains(key));
  EXPECT_FALSE(set.contains((5LL << 32) ^ 1));  // ky = 1 was never inserted
}

}  // namespace
}  // namespace formsim
