// The one file that includes the generated header, so that a new commit recompiles only this.
#include "scara/provenance/gather.hpp"

#include "scara_build_commit.hpp"

namespace scara::provenance {

BuildCommit build_commit() {
  BuildCommit commit{SCARA_BUILD_COMMIT, std::nullopt};
  if (SCARA_BUILD_DIRTY >= 0) commit.dirty = SCARA_BUILD_DIRTY == 1;
  return commit;
}

}  // namespace scara::provenance
