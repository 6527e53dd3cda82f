#include "scara/monitor/report.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fcntl.h>
#include <unistd.h>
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

TraceWriter::TraceWriter(const std::string& path, int rows_per_flush)
    : path_(path), rows_per_flush_(rows_per_flush < 1 ? 1 : rows_per_flush) {
  descriptor_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (descriptor_ < 0) throw std::runtime_error("cannot open trace '" + path + "': " + std::strerror(errno));
  buffer_.reserve(static_cast<std::size_t>(rows_per_flush_ + 1) * 320);
  buffer_ = "t,q1,q2,q3,q4,qd1,qd2,qd3,qd4,tau1,tau2,tau3,tau4\n";
  flush();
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
