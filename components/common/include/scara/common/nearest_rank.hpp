#pragma once
/// The one percentile definition of the project (latency summaries, histograms, the arbiter's
/// bumpless levels): nearest rank.

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace scara {

/// The 1-based rank of the p-th percentile of n samples by nearest rank, r = ⌈p n⌉ clamped to
/// [1, n] (p is clamped to [0, 1]); 0 when n = 0. The percentile is the r-th smallest sample.
inline std::uint64_t nearest_rank(double p, std::uint64_t n) noexcept {
  if (n == 0) return 0;
  const auto r = static_cast<std::uint64_t>(std::ceil(std::clamp(p, 0.0, 1.0) * static_cast<double>(n)));
  return std::clamp<std::uint64_t>(r, 1, n);
}

}  // namespace scara
