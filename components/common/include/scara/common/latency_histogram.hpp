#pragma once
// A fixed-bin latency histogram for the 1 kHz loop: constant memory, O(1) insertion with no
// allocation (so it can sit on the real-time path), percentiles by nearest rank on the bins.
//
// Bins are `bin_width_ns` wide from 0 to `bin_count · bin_width_ns`; larger values go to an
// overflow bin but still update the exact maximum. A percentile p is the upper edge of the first
// bin at which the cumulative count reaches ⌈p · N⌉, so it over-states the true value by less
// than one bin width (1 µs by default) and is exact for the maximum.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "scara/common/nearest_rank.hpp"

namespace scara {

class LatencyHistogram {
 public:
  explicit LatencyHistogram(std::int64_t bin_width_ns = 1000, std::size_t bin_count = 20000)
      : bin_width_ns_(bin_width_ns > 0 ? bin_width_ns : 1), bins_(bin_count + 1, 0) {}

  void add(std::int64_t value_ns) noexcept {
    const std::int64_t clamped = std::max<std::int64_t>(value_ns, 0);
    const auto index = static_cast<std::size_t>(clamped / bin_width_ns_);
    ++bins_[std::min(index, bins_.size() - 1)];
    ++count_;
    max_ns_ = std::max(max_ns_, clamped);
  }

  std::uint64_t count() const noexcept { return count_; }
  std::int64_t max_ns() const noexcept { return max_ns_; }
  std::int64_t bin_width_ns() const noexcept { return bin_width_ns_; }
  const std::vector<std::uint64_t>& bins() const noexcept { return bins_; }  // last = overflow

  // Nearest-rank percentile, p in (0, 1]; 0 when empty.
  std::int64_t percentile_ns(double p) const noexcept {
    if (count_ == 0) return 0;
    const std::uint64_t rank = nearest_rank(p, count_);
    std::uint64_t cumulative = 0;
    for (std::size_t i = 0; i + 1 < bins_.size(); ++i) {
      cumulative += bins_[i];
      if (cumulative >= rank) {
        return std::min(static_cast<std::int64_t>(i + 1) * bin_width_ns_, max_ns_);
      }
    }
    return max_ns_;  // the rank falls in the overflow bin
  }

  void merge(const LatencyHistogram& other) {
    if (other.bin_width_ns_ != bin_width_ns_ || other.bins_.size() != bins_.size()) return;
    for (std::size_t i = 0; i < bins_.size(); ++i) bins_[i] += other.bins_[i];
    count_ += other.count_;
    max_ns_ = std::max(max_ns_, other.max_ns_);
  }

 private:
  std::int64_t bin_width_ns_;
  std::vector<std::uint64_t> bins_;
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

}  // namespace scara
