"""The launcher's small JSON files (pids.json, swap replies, report.json merges) and the status
files the nodes rewrite (live_plant.json, live_monitor.json)."""
import json
import os
import sys


def read_json(path):
    """The file's JSON value, or None for a missing, unreadable or half-written file."""
    try:
        with open(path, encoding="utf-8") as handle:
            return json.load(handle)
    except (OSError, ValueError):
        return None


def read_text(path):
    try:
        with open(path, encoding="utf-8") as handle:
            return handle.read()
    except (OSError, UnicodeDecodeError):
        return None


def write_json(path, value):
    """Written to a temporary file and renamed: a reader never sees half a file."""
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as handle:
        json.dump(value, handle, indent=1)
    os.replace(tmp, path)


_WRITE_WARNED = set()


def try_write_json(path, value):
    """write_json that reports a failure (disk full mid-run, ...) once per file instead of raising:
    the supervision and the clean-up of the children must go on."""
    try:
        write_json(path, value)
        _WRITE_WARNED.discard(path)
        return True
    except OSError as error:
        try:
            os.remove(path + ".tmp")
        except OSError:
            pass
        if path not in _WRITE_WARNED:
            _WRITE_WARNED.add(path)
            print(f"deploy/launch: cannot write {path}: {error.strerror}", file=sys.stderr, flush=True)
        return False
