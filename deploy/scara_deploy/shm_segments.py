"""Fast DDS data-sharing segments in /dev/shm (`fast_datasharing_<participant>_<entity>`): which
exist, which a live process maps, and removing those no live process maps. Fast DDS 2.9 removes a
segment when its writer or reader is deleted cleanly; a process that dies (SIGKILL, a crash) leaves
its segments behind, and `fastdds shm clean` does not know them (docs/deployment.md "Shared-memory
segments"). Used by deploy/shm-clean and by the launcher's teardown. Never by name alone: a segment
is removed only if no /proc/PID/maps names it, in two scans a moment apart (a segment created
between shm_open and mmap is not taken for an orphan)."""
import os
import time

PREFIX = "fast_datasharing_"
SHM = "/dev/shm"


def present(shm_dir=SHM):
    """The data-sharing segments in `shm_dir`, sorted."""
    try:
        return sorted(name for name in os.listdir(shm_dir) if name.startswith(PREFIX))
    except FileNotFoundError:
        return []


def mapped(shm_dir=SHM, proc="/proc"):
    """(names of the segments of `shm_dir` some live process maps, processes whose maps could not
    be read)."""
    prefix = os.path.join(shm_dir, PREFIX)
    names, unreadable = set(), 0
    for pid in os.listdir(proc):
        if not pid.isdigit():
            continue
        try:
            with open(os.path.join(proc, pid, "maps"), encoding="utf-8", errors="replace") as handle:
                for line in handle:
                    at = line.find(prefix)
                    if at >= 0:
                        names.add(os.path.basename(line[at:].split()[0]))
        except (FileNotFoundError, ProcessLookupError):
            continue  # it exited while we looked
        except PermissionError:
            unreadable += 1
    return names, unreadable


def orphans(candidates, mapped_names):
    """The candidates no live process maps (pure)."""
    return sorted(set(candidates) - set(mapped_names))


def _owned_by_me(path):
    """True for a segment this user owns; False for another's, and for one that is gone meanwhile
    (its owner's clean shutdown: two deployments at once remove their own while we look)."""
    try:
        return os.stat(path).st_uid == os.getuid()
    except FileNotFoundError:
        return False


def clean(candidates=None, dry_run=False, shm_dir=SHM, proc="/proc", settle_s=0.05):
    """Removes (or with dry_run only lists) the segments among `candidates` (default: all present)
    that no live process maps. Where some process's maps cannot be read, only segments owned by
    this user are touched. Returns (removed or removable names, kept names, unreadable count)."""
    names = present(shm_dir) if candidates is None else [n for n in candidates if os.path.exists(os.path.join(shm_dir, n))]
    first, unreadable = mapped(shm_dir, proc)
    time.sleep(settle_s)
    second, more = mapped(shm_dir, proc)
    unreadable = max(unreadable, more)
    gone = orphans(names, first | second)
    if unreadable:
        gone = [n for n in gone if _owned_by_me(os.path.join(shm_dir, n))]
    kept = sorted(set(names) - set(gone))
    if not dry_run:
        removed = []
        for name in gone:
            try:
                os.unlink(os.path.join(shm_dir, name))
                removed.append(name)
            except FileNotFoundError:
                pass  # removed meanwhile (its owner's clean shutdown)
        gone = removed
    return gone, kept, unreadable
