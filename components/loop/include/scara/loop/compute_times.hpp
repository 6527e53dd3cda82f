#pragma once
/// Each controller's update() times, as its commands carried them (TorqueCommand.compute_time_ns),
/// over every command the plant accepted from it. The plant gathers them: it receives every
/// command anyway, so no observer needs a reader on the command topic, whose every sample would
/// wake it on the loop's critical path (docs/dds.md, "Observers off the critical path").
///
///   add(id, t):   t < 0 (not measured) or an id the arbiter does not accept: ignored;
///                 otherwise one sample into id's histogram (0.1 µs bins up to 10 ms, then an
///                 overflow bin; the maximum exact)
///   summaries():  per id with samples, in arbiter slot order: nearest-rank p50, p90, p99, p99.9
///                 (≤ one bin above the exact value) and the exact maximum
///
/// Pure: std only; the histograms are allocated at construction, add() allocates nothing.
/// `ctest -R ComputeTimes` checks each rule.

#include <cstdint>
#include <vector>

#include "scara/common/latency_histogram.hpp"
#include "scara/loop/run_figures.hpp"

namespace scara::loop {

class ComputeTimes {
 public:
  /// `controller_ids`: the arbiter's accepted ids, in slot order.
  explicit ComputeTimes(std::vector<std::int32_t> controller_ids = {})
      : ids_(std::move(controller_ids)), histograms_(ids_.size(), LatencyHistogram(kBinNs, kBins)) {}

  void add(std::int32_t controller_id, std::int64_t compute_ns) noexcept {
    if (compute_ns < 0) return;
    for (std::size_t i = 0; i < ids_.size(); ++i) {
      if (ids_[i] == controller_id) {
        histograms_[i].add(compute_ns);
        return;
      }
    }
  }

  std::vector<ComputeSummary> summaries() const {
    std::vector<ComputeSummary> out;
    for (std::size_t i = 0; i < ids_.size(); ++i) {
      const LatencyHistogram& h = histograms_[i];
      if (h.count() == 0) continue;
      out.push_back({ids_[i], {h.count(), h.percentile_ns(0.50), h.percentile_ns(0.90), h.percentile_ns(0.99),
                               h.percentile_ns(0.999), h.max_ns()}});
    }
    return out;
  }

 private:
  static constexpr std::int64_t kBinNs = 100;     // 0.1 µs
  static constexpr std::size_t kBins = 100000;    // up to 10 ms
  std::vector<std::int32_t> ids_;
  std::vector<LatencyHistogram> histograms_;
};

}  // namespace scara::loop
