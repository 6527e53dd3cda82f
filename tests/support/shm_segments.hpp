#pragma once
// The Fast DDS data-sharing segments in /dev/shm, as deploy/scara_deploy/shm_segments.py sees them:
// a segment is left over only when no live process maps it (/proc/*/maps), never by its name alone.

#include <set>
#include <string>
#include <vector>

namespace scara::test {

/// The name prefix of Fast DDS's data-sharing segments.
inline constexpr const char* kDataSharingPrefix = "fast_datasharing_";

/// The names of the segments in /dev/shm whose names start with `prefix`, now.
std::set<std::string> shm_segments(const std::string& prefix = kDataSharingPrefix);
/// The segments present now that were not in `before` and that no live process maps: what the
/// processes started since then left behind (a clean exit removes its own).
std::vector<std::string> segments_left_since(const std::set<std::string>& before,
                                             const std::string& prefix = kDataSharingPrefix);
/// Removes what segments_left_since(before) finds twice, 50 ms apart (a segment being created maps
/// a moment later); returns how many were removed.
std::size_t remove_segments_left_since(const std::set<std::string>& before,
                                       const std::string& prefix = kDataSharingPrefix);

}  // namespace scara::test
