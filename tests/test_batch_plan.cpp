// The order a batch renders in (grouped so the caches hit) and its shards (disjoint,
// together the whole manifest).
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "batch_plan.hpp"

namespace {

using pem::api::BatchItem;
using pem::api::plan_batch;
using pem::api::Shard;

std::vector<BatchItem> items_of(const std::vector<std::string>& order_keys) {
  std::vector<BatchItem> items;
  for (size_t i = 0; i < order_keys.size(); ++i) {
    BatchItem item;
    item.index = i;
    item.order_key = order_keys[i];
    items.push_back(item);
  }
  return items;
}

std::vector<size_t> indices(const std::vector<BatchItem>& items) {
  std::vector<size_t> out;
  for (const auto& i : items) out.push_back(i.index);
  return out;
}

TEST(BatchPlan, ItemsAreGroupedByProbeThenSceneInManifestOrderWithin) {
  const auto planned = plan_batch(items_of({"p2\na", "p1\nb", "p1\na", "p2\na", "p1\nb", "p1\na"}));
  EXPECT_EQ(indices(planned), (std::vector<size_t>{2, 5, 1, 4, 0, 3}));
}

TEST(BatchPlan, ShardsCoverEveryItemExactlyOnce) {
  for (size_t n : {0u, 1u, 5u, 17u, 100u})
    for (uint32_t count : {1u, 2u, 3u, 7u}) {
      std::vector<std::string> keys;
      for (size_t i = 0; i < n; ++i) keys.push_back("p\n" + std::to_string(i % 4));
      std::multiset<size_t> covered;
      size_t smallest = n, largest = 0;
      for (uint32_t index = 1; index <= count; ++index) {
        const auto share = plan_batch(items_of(keys), Shard{index, count});
        for (const auto& item : share) covered.insert(item.index);
        smallest = std::min(smallest, share.size());
        largest = std::max(largest, share.size());
      }
      std::multiset<size_t> all;
      for (size_t i = 0; i < n; ++i) all.insert(i);
      EXPECT_EQ(covered, all) << n << " items, " << count << " shards";
      EXPECT_LE(largest - smallest, 1u) << n << " items, " << count << " shards";
    }
}

TEST(BatchPlan, AShardKeepsAScenesViewsTogether) {
  // Two scenes of three views each, interleaved in the manifest, over two machines.
  const std::vector<std::string> keys{"p\na", "p\nb", "p\na", "p\nb", "p\na", "p\nb"};
  EXPECT_EQ(indices(plan_batch(items_of(keys), Shard{1, 2})), (std::vector<size_t>{0, 2, 4}));
  EXPECT_EQ(indices(plan_batch(items_of(keys), Shard{2, 2})), (std::vector<size_t>{1, 3, 5}));
}

TEST(BatchPlan, AShardIsReadOneBased) {
  const auto shard = pem::api::parse_shard("1/4");
  ASSERT_TRUE(shard.ok());
  EXPECT_EQ(shard->index, 1u);
  EXPECT_EQ(shard->count, 4u);
  EXPECT_TRUE(pem::api::parse_shard("4/4").ok());
}

TEST(BatchPlan, AShardOutsideOneToNIsRefused) {
  for (const char* text : {"0/4", "5/4", "1/0", "a/b", "3", "1/4x", "/4", ""})
    EXPECT_FALSE(pem::api::parse_shard(text).ok()) << text;
}

}  // namespace
