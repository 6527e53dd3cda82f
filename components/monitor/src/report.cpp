#include "scara/monitor/report.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>
#include <limits>
#include <vector>
#include <sstream>
#include <stdexcept>

namespace scara {

namespace {
std::vector<double> joint_list(const JointVector& v) { return std::vector<double>(v.data(), v.data() + kJointCount); }
}  // namespace

nlohmann::json bumpless_json(const loop::ArbitrationEvent& e) {
  // The laws' own level: max(2 p99, max) of |Δτ| over the 1000 periods before the switch and over
  // the 1000 from 600 after it, per joint; the ratio is the largest |Δτ| of the 500 periods from the
  // switch over that level (loop/arbiter.hpp; docs/deployment.md "Bumpless under real timing").
  std::vector<double> level, ratio;
  for (int j = 0; j < kJointCount; ++j) {
    double l = std::max(2.0 * e.level_p99_before(j), e.level_max_before(j));
    if (e.level_settled_samples > 0) l = std::max({l, 2.0 * e.level_p99_settled(j), e.level_max_settled(j)});
    level.push_back(l);
    ratio.push_back(l > 0.0 ? e.max_change_after_switch(j) / l : std::numeric_limits<double>::quiet_NaN());
  }
  const auto joints = joint_list;
  return {{"switch_period", e.switch_period},
          {"level", level},
          {"max_change_after_switch", joints(e.max_change_after_switch)},
          {"after_switch_periods", e.after_switch_samples},
          {"ratio", ratio},
          {"p99_change_before_switch", joints(e.level_p99_before)},
          {"max_change_before_switch", joints(e.level_max_before)},
          {"before_switch_periods", e.level_before_samples},
          {"p99_change_settled", joints(e.level_p99_settled)},
          {"max_change_settled", joints(e.level_max_settled)},
          {"settled_periods", e.level_settled_samples}};
}

nlohmann::json arbitration_json(const loop::DecisionRecord& f, double period_s, bool wall_clock) {
  nlohmann::json events = nlohmann::json::array();
  const auto joints = joint_list;
  for (const loop::ArbitrationEvent& e : f.events) {
    nlohmann::json smoothness = nullptr;
    if (e.kind == loop::EventKind::kSwap) {
      // The largest |Δτ| after the swap against the loop's own p99 before it, per joint.
      std::vector<double> ratio;
      for (int j = 0; j < kJointCount; ++j) {
        ratio.push_back(e.p99_change_before(j) > 0.0 ? e.max_change_after(j) / e.p99_change_before(j)
                                                     : std::numeric_limits<double>::quiet_NaN());
      }
      smoothness = {{"blend_periods", e.blend_periods},
                    {"step", joints(e.step)},
                    {"max_change_after", joints(e.max_change_after)},
                    {"p99_change_before", joints(e.p99_change_before)},
                    {"before_periods", e.before_samples},
                    {"after_periods", 100},
                    {"max_after_over_p99_before", ratio}};
    }
    if (e.switch_period >= 0) {
      if (smoothness.is_null()) smoothness = nlohmann::json::object();
      smoothness.update(bumpless_json(e));
    }
    events.push_back({{"smoothness", smoothness},
                      {"kind", loop::to_string(e.kind)},
                      {"period", e.period},
                      {"t_s", static_cast<double>(e.period) * period_s},
                      {"from", e.from},
                      {"to", e.to},
                      {"torque_step", e.torque_step},
                      {"last_from_period", e.last_from_period},
                      {"first_served_period", e.first_served_period},
                      {"missed_periods", e.missed_periods},
                      {"takeover_ms", wall_clock && e.takeover_ns >= 0 ? nlohmann::json(static_cast<double>(e.takeover_ns) / 1e6)
                                                                       : nlohmann::json(nullptr)}});
  }
  return {{"final_active_id", f.final_active_id},
          {"served_by_standby", f.served_by_standby},
          {"promotion_requests", f.promotion_requests},
          {"slew_limited_periods", f.slew_limited_periods},
          {"events", events}};
}

nlohmann::json rejected_commands_json(const loop::RejectionCounts& r) {
  return {{"non_finite", r.non_finite},
          {"stale_or_duplicate", r.stale},
          {"unknown_controller", r.unknown_controller},
          {"late", r.late},
          {"out_of_range", r.out_of_range}};
}

nlohmann::json command_loss_json(const loop::DecisionRecord& f, double period_s) {
  const bool stopped = f.stop_period >= 0;
  const int budget = f.command_loss.hold_periods + f.command_loss.ramp_periods;
  return {{"hold_periods", f.command_loss.hold_periods},
          {"ramp_periods", f.command_loss.ramp_periods},
          {"held_periods", f.held_periods},
          {"ramped_periods", f.ramped_periods},
          {"stopped_periods", f.stopped_periods},
          {"waiting_periods", f.waiting_periods},
          {"safe_stop", stopped},
          {"safe_stop_period", stopped ? nlohmann::json(f.stop_period) : nlohmann::json(nullptr)},
          {"safe_stop_t_s", stopped ? nlohmann::json(static_cast<double>(f.stop_period) * period_s) : nlohmann::json(nullptr)},
          {"reason", stopped ? nlohmann::json("no accepted command for " + std::to_string(budget) +
                                              " periods (hold " + std::to_string(f.command_loss.hold_periods) +
                                              ", ramp " + std::to_string(f.command_loss.ramp_periods) +
                                              "): torque off, latched")
                             : nlohmann::json(nullptr)}};
}

nlohmann::json provenance_json(const Provenance& p) {
  const auto optional = [](const auto& value) { return value ? nlohmann::json(*value) : nlohmann::json(nullptr); };
  return {{"scenario", {{"file", p.scenario_file}, {"sha256", p.scenario_sha256}}},
          {"overrides", p.overrides},
          {"commit", {{"id", p.commit}, {"dirty", optional(p.commit_dirty)}}},
          {"command_line", p.command_line},
          {"versions", {{"fastdds", optional(p.fastdds)}, {"cyclonedds", optional(p.cyclonedds)},
                        {"eigen", p.eigen}, {"compiler", p.compiler}}},
          {"host", p.host},
          {"started_utc", p.started_utc}};
}

nlohmann::json make_report(const RunDescription& run, const TrackingMetrics& metrics,
                           const ControlEffort& effort, std::int64_t periods) {
  nlohmann::json joints = nlohmann::json::array();
  const JointVector iae_mean = metrics.iae_mean();
  const JointVector tau_rms = effort.rms();
  const JointVector tau_tv = effort.total_variation_per_s();
  for (int j = 0; j < kJointCount; ++j) {
    joints.push_back({{"mape", metrics.mape()(j)}, {"iae", metrics.iae()(j)}, {"iae_mean", iae_mean(j)},
                      {"tau_rms", tau_rms(j)}, {"tau_tv_per_s", tau_tv(j)}});
  }
  return {{"schema_version", kReportSchemaVersion}, {"provenance", provenance_json(run.provenance)},
          {"scenario", run.scenario},   {"controller", run.controller},
          {"trajectory", run.trajectory}, {"clock", run.clock},
          {"disturbance", run.disturbance}, {"duration_s", metrics.duration_s()},
          {"periods", periods},          {"joints", joints}};
}


void write_report(const std::string& path, const nlohmann::json& report) {
  // 17 significant digits so that a report read back reproduces every double exactly.
  write_file_atomically(path, report.dump(2) + "\n", "report");
}

namespace {
constexpr const char* kTraceHeader = "t,q1,q2,q3,q4,qd1,qd2,qd3,qd4,tau1,tau2,tau3,tau4\n";

// Length of the prefix of `text` that ends with its last newline (0: none).
std::size_t complete_prefix(const std::string& text) {
  const auto at = text.rfind('\n');
  return at == std::string::npos ? 0 : at + 1;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TraceWriter::TraceWriter(const std::string& path, int rows_per_flush, bool append)
    : path_(path), rows_per_flush_(rows_per_flush < 1 ? 1 : rows_per_flush) {
  buffer_.reserve(static_cast<std::size_t>(rows_per_flush_ + 1) * 320);
  const std::string existing = append ? slurp(path) : std::string();
  const std::size_t keep = complete_prefix(existing);
  if (append && keep > 0 && existing.compare(0, std::strlen(kTraceHeader), kTraceHeader) == 0) {
    descriptor_ = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
    if (descriptor_ < 0) throw std::runtime_error("cannot open trace '" + path + "': " + std::strerror(errno));
    if (::ftruncate(descriptor_, static_cast<off_t>(keep)) != 0 ||
        ::lseek(descriptor_, 0, SEEK_END) < 0) {
      throw std::runtime_error("cannot cut the partial row of trace '" + path + "': " + std::strerror(errno));
    }
    offset_ = complete_offset_ = static_cast<off_t>(keep);
    return;
  }
  descriptor_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (descriptor_ < 0) throw std::runtime_error("cannot open trace '" + path + "': " + std::strerror(errno));
  header_lines_ = 1;
  buffer_ = kTraceHeader;
  flush();
}

std::vector<TraceRow> read_trace(const std::string& path) {
  std::vector<TraceRow> rows;
  const std::string text = slurp(path);
  const std::size_t end = complete_prefix(text);
  std::size_t at = text.find('\n');
  if (at == std::string::npos || at + 1 > end) return rows;
  ++at;  // past the header
  while (at < end) {
    const std::size_t line_end = text.find('\n', at);
    const std::string line = text.substr(at, line_end - at);
    at = line_end + 1;
    double v[13];
    int n = 0;
    const char* p = line.c_str();
    char* next = nullptr;
    for (; n < 13; ++n) {
      v[n] = std::strtod(p, &next);
      if (next == p) break;
      p = next;
      if (*p == ',') ++p;
    }
    if (n != 13) continue;  // not a full row
    TraceRow row;
    row.t = v[0];
    for (int j = 0; j < kJointCount; ++j) {
      row.q(j) = v[1 + j];
      row.qd(j) = v[5 + j];
      row.tau(j) = v[9 + j];
    }
    rows.push_back(row);
  }
  return rows;
}


nlohmann::json percentiles_us(const LatencyHistogram& h) {
  const auto us = [](std::int64_t ns) { return static_cast<double>(ns) / 1e3; };
  return {{"p50", us(h.percentile_ns(0.50))},   {"p90", us(h.percentile_ns(0.90))},
          {"p99", us(h.percentile_ns(0.99))},   {"p999", us(h.percentile_ns(0.999))},
          {"max", us(h.max_ns())},              {"samples", h.count()}};
}

nlohmann::json timing_report(const TimingMonitor& timing, std::size_t list_cap) {
  nlohmann::json sources = nlohmann::json::object();
  nlohmann::json lists = nlohmann::json::object();
  for (int s = 0; s < kMissSourceCount; ++s) {
    const auto source = static_cast<MissSource>(s);
    sources[source_name(source)] = timing.timeline().count(source);
    lists[source_name(source)] = nlohmann::json::array();
  }
  std::array<std::size_t, kMissSourceCount> listed{};
  for (const MissEvent& e : timing.timeline().events()) {
    auto& n = listed[static_cast<std::size_t>(e.source)];
    if (n++ >= list_cap) continue;
    nlohmann::json item = {{"t", e.t_s}, {"period", e.period}, {"mono_ns", e.mono_ns}};
    if (e.detail_ns != 0) item["interarrival_ms"] = static_cast<double>(e.detail_ns) / 1e6;
    lists[source_name(e.source)].push_back(item);
  }
  nlohmann::json truncated = nlohmann::json::object();
  for (int s = 0; s < kMissSourceCount; ++s) {
    const auto source = static_cast<MissSource>(s);
    const std::uint64_t count = timing.timeline().count(source);
    truncated[source_name(source)] = count > list_cap ? count - list_cap : 0;
  }
  sources["plant_unlocated"] = timing.unlocated_plant_misses();
  sources["plant_before_join"] = timing.plant_misses_before_join();
  sources["plant_longest_run"] = timing.timeline().longest_run(MissSource::kPlant);
  sources["state_late_periods"] = timing.late_state_periods();
  sources["dds_deadline_status"] = nullptr;  // not used: misfires at 1-2 ms periods in Fast DDS 2.9.1
  nlohmann::json compute = nlohmann::json::object();
  for (const auto& [id, histogram] : timing.compute()) compute[std::to_string(id)] = percentiles_us(histogram);
  const auto stream = [](const StreamWatch& w) {
    return nlohmann::json{{"first_seq", w.started() ? static_cast<std::int64_t>(w.first_seq()) : -1},
                          {"last_seq", w.started() ? static_cast<std::int64_t>(w.last_seq()) : -1},
                          {"received", w.received()},
                          {"gaps", w.missing()},
                          {"late", w.late()},
                          {"late_after_ms", static_cast<double>(w.late_after_ns()) / 1e6},
                          {"out_of_order", w.out_of_order()},
                          {"interarrival_us", percentiles_us(w.interarrival())}};
  };
  return {{"deadline_miss_sources", sources},
          {"miss_timeline", {{"events", lists}, {"truncated", truncated},
                             {"stored", timing.timeline().events().size()},
                             {"dropped", timing.timeline().dropped()}}},
          {"monitor_latency_us", percentiles_us(timing.latency())},
          {"plant_wake_jitter_us", percentiles_us(timing.wake_late())},
          {"controller_compute_us", compute},
          {"arrivals", {{"state", stream(timing.states())}, {"reference", stream(timing.references())}}}};
}

void write_histogram_csv(const std::string& path, const LatencyHistogram& h) {
  std::string text = "bin_us,count\n";
  char line[64];
  const auto& bins = h.bins();
  for (std::size_t i = 0; i < bins.size(); ++i) {
    if (bins[i] == 0) continue;
    const double lower_us = static_cast<double>(static_cast<std::int64_t>(i) * h.bin_width_ns()) / 1e3;
    std::snprintf(line, sizeof line, "%g,%llu\n", lower_us, static_cast<unsigned long long>(bins[i]));
    text += line;
  }
  write_file_atomically(path, text);
}

void write_misses_csv(const std::string& path, const MissTimeline& timeline) {
  std::vector<MissEvent> events = timeline.events();
  std::stable_sort(events.begin(), events.end(), [](const MissEvent& a, const MissEvent& b) { return a.period < b.period; });
  std::string text = "t,period,source\n";
  char line[96];
  for (const MissEvent& e : events) {
    std::snprintf(line, sizeof line, "%.6f,%lld,%s\n", e.t_s, static_cast<long long>(e.period), source_name(e.source));
    text += line;
  }
  write_file_atomically(path, text);
}

TraceWriter::~TraceWriter() {
  try {
    flush();
  } catch (const std::exception&) {
    // Nothing to report to from a destructor; an explicit flush() reports the error.
  }
  if (descriptor_ >= 0) ::close(descriptor_);
}

void TraceWriter::write(double time_s, const JointVector& q, const JointVector& qd, const JointVector& tau) {
  if (failed_) return;
  char row[512];
  int length = std::snprintf(row, sizeof row, "%.17g", time_s);
  const auto append = [&](const JointVector& values) {
    for (int j = 0; j < kJointCount; ++j) {
      length += std::snprintf(row + length, sizeof row - static_cast<std::size_t>(length), ",%.17g", values(j));
    }
  };
  append(q);
  append(qd);
  append(tau);
  row[length++] = '\n';
  buffer_.append(row, static_cast<std::size_t>(length));
  ++rows_;
  if (++pending_rows_ >= rows_per_flush_) flush();
}

void TraceWriter::flush() {
  if (failed_) return;
  std::size_t written = 0;
  while (written < buffer_.size()) {
    const ssize_t result = ::write(descriptor_, buffer_.data() + written, buffer_.size() - written);
    if (result < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      // Cut a partial row the short write may have left, so the file ends with a whole row.
      if (offset_ != complete_offset_ && ::ftruncate(descriptor_, complete_offset_) == 0) offset_ = complete_offset_;
      failed_ = true;
      buffer_.clear();
      pending_rows_ = 0;
      throw std::runtime_error("cannot write trace '" + path_ + "': " + reason);
    }
    const char* chunk = buffer_.data() + written;
    for (ssize_t i = 0; i < result; ++i) {
      if (chunk[i] == '\n') {
        ++newlines_on_disk_;
        complete_offset_ = offset_ + static_cast<off_t>(i) + 1;
      }
    }
    offset_ += static_cast<off_t>(result);
    written += static_cast<std::size_t>(result);
    rows_on_disk_ = newlines_on_disk_ - header_lines_;
  }
  buffer_.clear();
  pending_rows_ = 0;
}

}  // namespace scara
