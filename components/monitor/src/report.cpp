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
#include <sstream>
#include <stdexcept>

namespace scara {

nlohmann::json make_report(const RunDescription& run, const TrackingMetrics& metrics,
                           std::int64_t periods) {
  nlohmann::json joints = nlohmann::json::array();
  const JointVector iae_mean = metrics.iae_mean();
  for (int j = 0; j < kJointCount; ++j) {
    joints.push_back({{"mape", metrics.mape()(j)}, {"iae", metrics.iae()(j)}, {"iae_mean", iae_mean(j)}});
  }
  return {{"scenario", run.scenario},   {"controller", run.controller},
          {"trajectory", run.trajectory}, {"clock", run.clock},
          {"disturbance", run.disturbance}, {"duration_s", metrics.duration_s()},
          {"periods", periods},          {"joints", joints}};
}

void write_report(const std::string& path, const nlohmann::json& report) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    if (!out) {
      throw std::runtime_error("cannot write report '" + temporary + "': " + std::strerror(errno));
    }
    // 17 significant digits so that a report read back reproduces every double exactly.
    out << report.dump(2) << '\n';
    out.flush();
    if (!out) throw std::runtime_error("cannot write report '" + temporary + "': write failed (disk full?)");
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) throw std::runtime_error("cannot move report into place at '" + path + "': " + error.message());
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
    return;
  }
  descriptor_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (descriptor_ < 0) throw std::runtime_error("cannot open trace '" + path + "': " + std::strerror(errno));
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

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc | std::ios::binary);
    if (!out) throw std::runtime_error("cannot write '" + temporary + "': " + std::strerror(errno));
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write '" + temporary + "': write failed (disk full?)");
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) throw std::runtime_error("cannot move '" + temporary + "' to '" + path + "': " + error.message());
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
  std::size_t written = 0;
  while (written < buffer_.size()) {
    const ssize_t result = ::write(descriptor_, buffer_.data() + written, buffer_.size() - written);
    if (result < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      buffer_.erase(0, written);  // keep what was not written, for a retry
      throw std::runtime_error("cannot write trace '" + path_ + "': " + reason);
    }
    written += static_cast<std::size_t>(result);
  }
  buffer_.clear();
  pending_rows_ = 0;
}

}  // namespace scara
