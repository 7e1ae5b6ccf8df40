#include "batch_plan.hpp"

#include <algorithm>
#include <charconv>
#include <string>

namespace pem::api {
namespace {

bool read_number(std::string_view text, uint32_t& out) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && end == text.data() + text.size() && !text.empty();
}

}  // namespace

Expected<Shard> parse_shard(std::string_view text) {
  const size_t slash = text.find('/');
  Shard shard;
  if (slash == std::string_view::npos || !read_number(text.substr(0, slash), shard.index) ||
      !read_number(text.substr(slash + 1), shard.count) || shard.count < 1 || shard.index < 1 ||
      shard.index > shard.count)
    return make_error(ErrorCode::InvalidArgument,
                      "shard '" + std::string(text) + "' must be I/N with 1 <= I <= N (1/4 is the first of four)");
  return shard;
}

std::vector<BatchItem> plan_batch(std::vector<BatchItem> items, const Shard& shard) {
  std::stable_sort(items.begin(), items.end(),
                   [](const BatchItem& a, const BatchItem& b) { return a.order_key < b.order_key; });
  // Run I of N is [floor((I-1)·n/N), floor(I·n/N)): the runs tile [0, n).
  const uint64_t n = items.size();
  const auto begin = std::ptrdiff_t(n * (shard.index - 1) / shard.count);
  const auto end = std::ptrdiff_t(n * shard.index / shard.count);
  return std::vector<BatchItem>(std::make_move_iterator(items.begin() + begin),
                                std::make_move_iterator(items.begin() + end));
}

}  // namespace pem::api
