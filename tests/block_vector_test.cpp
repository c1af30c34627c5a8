// BlockVector: the A-buffer's fragment pool grows by blocks, never moving what it holds.
#include "common/core/block_vector.h"

#include <gtest/gtest.h>

namespace reyes {
namespace {

struct Item {
  int a = 0;
  float b = 0;
};

TEST(BlockVector, GrowsByBlocksWithoutMovingItsElements) {
  BlockVector<Item, 4> v;  // blocks of 16
  EXPECT_EQ(v.capacity(), 0u);
  const Item* first = &v.emplace_back(Item{1, 0.0f});
  for (int i = 1; i < 100; ++i) v.push_back(Item{i + 1, i * 0.5f});
  EXPECT_EQ(v.size(), 100u);
  EXPECT_EQ(v.capacity(), 112u);  // 7 blocks: never more than one block beyond the size
  EXPECT_EQ(&v[0], first);        // not moved by 6 more blocks
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(v[i].a, i + 1);
    EXPECT_EQ(v[i].b, i * 0.5f);
  }
  v[37].a = -5;  // across a block boundary, by index
  EXPECT_EQ(v[37].a, -5);
  EXPECT_EQ(v[36].a, 37);
  v.reserve(200);
  EXPECT_EQ(v.capacity(), 208u);
  EXPECT_EQ(v.size(), 100u);
  v.clear();
  EXPECT_TRUE(v.empty());
  EXPECT_EQ(v.capacity(), 0u);
}

}  // namespace
}  // namespace reyes
