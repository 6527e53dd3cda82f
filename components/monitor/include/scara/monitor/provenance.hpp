#pragma once
// Where a report came from: report.json "provenance" (docs/report-schema.md). Plain data: the mains
// gather it (scara/provenance/gather.hpp, node side: files, environment, clock, host) and hand it
// to the report writer, so that no core reads a file, a clock or the environment for it.

#include <optional>
#include <string>
#include <vector>

namespace scara {

/// report.json "schema_version": raised when a field is renamed, re-typed or removed, or its
/// meaning changes; adding a field keeps it (docs/report-schema.md "Schema version").
inline constexpr int kReportSchemaVersion = 1;

struct Provenance {
  std::string scenario_file;           ///< the scenario file the run loaded, as an absolute path
  std::string scenario_sha256;         ///< SHA-256 of that file's bytes, 64 lowercase hex digits
  std::vector<std::string> overrides;  ///< the --set KEY=VALUE texts, in command-line order
  std::string commit = "unknown";      ///< `git rev-parse HEAD` of the sources the binary was built from
  std::optional<bool> commit_dirty;    ///< tracked files differed from that commit at build time; unknown: none
  std::string command_line;            ///< the user's command, shell-quoted (SCARA_COMMAND_LINE or argv)
  std::optional<std::string> fastdds;     ///< Fast DDS version the binary was built against; none: not linked
  std::optional<std::string> cyclonedds;  ///< Cyclone DDS version, where the binary links it
  std::string eigen;                   ///< Eigen version of the headers the binary was built with
  std::string compiler;                ///< compiler and version that built the binary
  std::string host;                    ///< gethostname()
  std::string started_utc;             ///< when the process started, ISO 8601 UTC (YYYY-MM-DDTHH:MM:SSZ)
};

}  // namespace scara
