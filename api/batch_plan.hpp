#pragma once
// The order a batch renders its items in, and the share of them one machine renders.
#include <cstdint>
#include <string_view>
#include <vector>

#include "batch_manifest.hpp"
#include "core/expected.hpp"

namespace pem::api {

// The I-th of N disjoint shares of a batch; I counts from 1 ("1/4" to "4/4").
struct Shard {
  uint32_t index = 1;
  uint32_t count = 1;
};

// "I/N" with 1 <= I <= N; else an InvalidArgument saying so.
Expected<Shard> parse_shard(std::string_view text);

// The items sorted by probe, then scene (BatchItem::order_key), manifest order within, so
// each probe's stacks are built once and each scene is loaded once and its views follow
// each other (its shadow maps reused); then the shard's share: that order cut into N runs
// whose sizes differ by at most one, the I-th of them. Each machine cuts the same manifest
// the same way, so N shards cover every item exactly once, and a scene's views mostly
// stay on one machine.
std::vector<BatchItem> plan_batch(std::vector<BatchItem> items, const Shard& shard = {});

}  // namespace pem::api
