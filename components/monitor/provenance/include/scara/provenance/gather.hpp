#pragma once
// Node side: gathers report.json's "provenance" (scara/monitor/provenance.hpp) for the mains that
// write a report (scara_inproc, scara_monitor). It reads the scenario file, the environment, the
// host name and the build's commit; the mains read the clock and the command line once, at their
// start (process_start), and set the middleware versions they link. No core includes this.

#include <chrono>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scara/monitor/provenance.hpp"

namespace scara::provenance {

/// What a main reads once, first thing: the user's command and the wall-clock start.
struct ProcessStart {
  std::string command_line;
  std::string started_utc;
};

/// The environment variable deploy/launch sets to its own command line (shlex.join of its argv)
/// before it starts anything, so that every process it starts reports the user's command.
inline constexpr const char* kCommandLineVariable = "SCARA_COMMAND_LINE";

/// command_line: $SCARA_COMMAND_LINE when set and not empty, else shell_join(argv);
/// started_utc: now, as utc_iso8601.
ProcessStart process_start(int argc, const char* const* argv);

/// Python's shlex.join: a word made only of [A-Za-z0-9_@%+=:,./-] stays as it is, any other (and
/// the empty word) is single-quoted with each ' written as '"'"', so that `sh` (and shlex.split)
/// read the words back exactly.
std::string shell_join(const std::vector<std::string>& words);

/// "YYYY-MM-DDTHH:MM:SSZ" (ISO 8601, UTC, whole seconds).
std::string utc_iso8601(std::chrono::system_clock::time_point when);

/// SHA-256 (OpenSSL's libcrypto) as 64 lowercase hex digits.
std::string sha256_hex(std::string_view bytes);
/// SHA-256 of a file's bytes, read in blocks; throws std::runtime_error naming the path and the
/// errno text when it cannot be read.
std::string sha256_file_hex(const std::string& path);

/// The commit of the sources this binary was built from and whether tracked files differed from
/// it, as the build found them (build_commit.cmake): "unknown" / no value outside a git checkout.
struct BuildCommit {
  std::string id;
  std::optional<bool> dirty;
};
BuildCommit build_commit();

/// Everything but the middleware versions (fastdds, cyclonedds: the main sets those it links).
/// `scenario_path` is the file the run loaded; recorded as an absolute path, with its SHA-256.
/// Throws std::runtime_error naming the scenario file when it cannot be read.
Provenance gather(const ProcessStart& start, const std::string& scenario_path, const std::vector<std::string>& overrides);

}  // namespace scara::provenance
