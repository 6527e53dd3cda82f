#pragma once
/// Which command writer answers for which accepted controller id, so that when a writer leaves the
/// domain (its process exited cleanly: the old controller `deploy/swap --to KIND` stops) the ids it
/// alone answered for are not waited for in lockstep (loop::LockstepWait::left). Pure and
/// preallocated: a writer is an opaque 16-byte key (the DDS instance handle's bytes); the caller
/// owns the threads (the plant node calls it under one mutex from its data and matching threads).

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "scara/loop/arbiter.hpp"  // kMaxControllers

namespace scara::loop {

class CommandWriters {
 public:
  using Key = std::array<std::uint8_t, 16>;
  static constexpr std::size_t kCapacity = 16;  ///< writers kept: a writer that left frees its entry; with all
                                                ///< 16 live, the oldest is replaced

  CommandWriters() = default;  ///< no accepted id yet
  /// `accepted_ids`: the arbiter's ids, in slot order (at most kMaxControllers).
  explicit CommandWriters(const std::vector<std::int32_t>& accepted_ids) noexcept {
    for (std::size_t i = 0; i < accepted_ids.size() && i < ids_.size(); ++i) ids_[count_++] = accepted_ids[i];
  }

  /// The arbiter slot of `id`, or -1 when it is not an accepted id.
  int slot_of(std::int32_t id) const noexcept {
    for (std::size_t i = 0; i < count_; ++i) {
      if (ids_[i] == id) return static_cast<int>(i);
    }
    return -1;
  }

  /// `writer` answered for `id`. Returns true when the pair was new (registered), false when it was
  /// known already or `id` is not accepted.
  bool note(std::int32_t id, const Key& writer) noexcept {
    if (slot_of(id) < 0) return false;
    Entry* slot = &entries_[0];  // a free entry (a writer that left), else the oldest live one
    for (Entry& e : entries_) {
      if (e.id == id && e.writer == writer) return false;
      if (slot->id >= 0 && (e.id < 0 || e.noted < slot->noted)) slot = &e;
    }
    *slot = {writer, id, ++noted_};
    return true;
  }

  /// `writer` left the domain: forgets it. Returns the ids, as a bit per arbiter slot, that no
  /// remaining writer answers for (0: none, or the writer was not known).
  std::uint32_t left(const Key& writer) noexcept {
    std::uint32_t gone = 0;
    for (Entry& e : entries_) {
      if (e.id < 0 || e.writer != writer) continue;
      gone |= 1U << slot_of(e.id);
      e.id = -1;
    }
    for (const Entry& e : entries_) {
      if (e.id >= 0) gone &= ~(1U << slot_of(e.id));  // another writer still answers for it
    }
    return gone;
  }

 private:
  struct Entry {
    Key writer{};
    std::int32_t id = -1;     ///< -1: free
    std::uint64_t noted = 0;  ///< when it was noted (the oldest live entry is replaced when all are live)
  };
  std::array<std::int32_t, kMaxControllers> ids_{};
  std::size_t count_ = 0;
  std::array<Entry, kCapacity> entries_{};
  std::uint64_t noted_ = 0;
};

}  // namespace scara::loop
