#pragma once
// report.json and trace.csv: the run's outputs, the same schema for every clock mode.
// Schema (docs/report-schema.md); later work adds fields, never renames these:
//   {"scenario", "controller", "trajectory", "clock", "duration_s", "periods",
//    "joints": [{"mape", "iae", "iae_mean"} × 4], ...}

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "scara/common/types.hpp"
#include "scara/monitor/tracking_metrics.hpp"

namespace scara {

struct RunDescription {
  std::string scenario;
  std::string controller;
  int trajectory = 1;
  std::string clock;  // "inproc", "lockstep", "realtime"
  bool disturbance = true;
};

nlohmann::json make_report(const RunDescription& run, const TrackingMetrics& metrics,
                           std::int64_t periods);

// Writes `report` to `path` atomically (temporary file, then rename). Throws std::runtime_error
// naming the path when it cannot be written.
void write_report(const std::string& path, const nlohmann::json& report);

// trace.csv: one row per control period, flushed as it goes so a killed writer leaves every
// complete row readable. Columns: t, q1..q4, qd1..qd4, tau1..tau4. Rows are collected in a
// buffer and handed to the kernel whole, in one write(2), every `rows_per_flush` rows: a
// killed writer loses at most those rows and never leaves a partial one.
class TraceWriter {
 public:
  // Throws std::runtime_error naming the path when it cannot be created.
  explicit TraceWriter(const std::string& path, int rows_per_flush = 100);
  ~TraceWriter();
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;

  void write(double time_s, const JointVector& position, const JointVector& desired_position,
             const JointVector& torque);
  void flush();  // throws std::runtime_error naming the path (disk full, ...)
  std::int64_t rows() const noexcept { return rows_; }

 private:
  std::string path_;
  int descriptor_ = -1;
  int rows_per_flush_;
  int pending_rows_ = 0;
  std::int64_t rows_ = 0;
  std::string buffer_;
};

}  // namespace scara
