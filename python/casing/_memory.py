"""How many bytes a new allocation may take now.

The least of three limits, each where it can be read (Linux):

- the system's available memory (``MemAvailable`` in ``/proc/meminfo``);
- the memory cgroup's headroom, over the process's cgroup and its ancestors
  (v2 ``memory.max`` less ``memory.current``, v1 ``memory.limit_in_bytes``
  less ``memory.usage_in_bytes``; reclaimable page cache, ``inactive_file``,
  counted as free). A container's limit is one of these: past it the kernel
  kills the process instead of failing an allocation;
- the address space left under ``RLIMIT_AS`` (``ulimit -v``): its soft limit
  less the process's ``VmSize``.
"""

from __future__ import annotations

import os
from pathlib import Path

#: Where the cgroup file systems are mounted.
CGROUP_ROOT = Path("/sys/fs/cgroup")


def available_memory() -> int | None:
    """Bytes of memory available now (see the module docs), or None if unknown."""
    known = [
        b for b in (_system_available(), cgroup_headroom(), _address_space_left()) if b is not None
    ]
    return max(0, min(known)) if known else None


def _read_int(path: Path) -> int | None:
    try:
        text = path.read_text(encoding="ascii").strip()
    except (OSError, ValueError):
        return None
    if text == "max":
        return None
    try:
        return int(text)
    except ValueError:
        return None


def _stat_value(path: Path, key: str) -> int:
    try:
        for line in path.read_text(encoding="ascii").splitlines():
            name, _, value = line.partition(" ")
            if name == key:
                return int(value)
    except (OSError, ValueError):
        pass
    return 0


def _system_available() -> int | None:
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


#: Per cgroup version: the hierarchy's folder under the root, the limit and
#: usage files, and the ``memory.stat`` key of reclaimable page cache.
_CGROUP_FILES = {
    "v2": ("", "memory.max", "memory.current", "inactive_file"),
    "v1": ("memory", "memory.limit_in_bytes", "memory.usage_in_bytes", "total_inactive_file"),
}


def cgroup_headroom(
    proc_cgroup: Path = Path("/proc/self/cgroup"), root: Path = CGROUP_ROOT
) -> int | None:
    """Bytes the process's memory cgroups let it allocate still, or None
    when no limit is set or none can be read (see the module docs)."""
    try:
        lines = proc_cgroup.read_text(encoding="ascii").splitlines()
    except (OSError, ValueError):
        return None
    room: list[int] = []
    for line in lines:
        _, controllers, path = (line.split(":", 2) + ["", ""])[:3]
        if controllers == "":
            version = "v2"  # the unified hierarchy
        elif "memory" in controllers.split(","):
            version = "v1"
        else:
            continue
        sub, limit_name, usage_name, cache_key = _CGROUP_FILES[version]
        top = root / sub if sub else root
        folder = top / path.strip().lstrip("/")
        # The limits of the ancestors apply too: walk up to the hierarchy's top.
        for d in [folder, *folder.parents]:
            limit = _read_int(d / limit_name)
            usage = _read_int(d / usage_name)
            # v1 reports "no limit" as a huge page-aligned number.
            if limit is not None and usage is not None and limit < 1 << 62:
                room.append(limit - usage + _stat_value(d / "memory.stat", cache_key))
            if d == top:
                break
    return max(0, min(room)) if room else None


def _address_space_left() -> int | None:
    try:
        import resource
    except ImportError:  # pragma: no cover - not on POSIX
        return None
    soft, _ = resource.getrlimit(resource.RLIMIT_AS)
    if soft == resource.RLIM_INFINITY:
        return None
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("VmSize:"):
                    return soft - int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return soft


def format_gb(n: int) -> str:
    """A size for messages: ``"24.27 GB"`` from 0.1 GB up, ``"2.5 MB"`` from
    0.1 MB up, else ``"100 bytes"`` (the binding's MemoryError messages
    print sizes the same way)."""
    if n >= 100_000_000:
        return f"{n / 1e9:.2f} GB"
    if n >= 100_000:
        return f"{n / 1e6:.1f} MB"
    return f"{n} bytes"
