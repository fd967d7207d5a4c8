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

``check_fits`` is the one size check of the package: every function and
command that can be asked for more than fits computes what it will hold from
its arguments' shapes (never materialising them: a broadcast view of 10¹²
rows is a size, not an allocation), and calls it before allocating. Its
``MemoryError`` gives the sizes in GB (``format_gb``) and what to reduce.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Literal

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


def format_gb(nbytes: int | float, digits: int = 3) -> str:
    """A size for messages, in decimal gigabytes: ``digits`` significant
    digits below 1000 GB (``"7.45 GB"``, ``"0.00745 GB"``), whole ones above
    (``"2,590,000 GB"``), a power of ten beyond 10^18 GB."""
    if nbytes >= 10**27:
        return f"10^{_digits(int(nbytes)) - 10} GB"
    gb = nbytes / 1e9
    return f"{gb:,.0f} GB" if gb >= 1000 else f"{gb:.{digits}g} GB"


def format_count(n: int) -> str:
    """A count for messages: ``"1,000,000"``, a power of ten beyond 10^18
    (a count of thousands of digits cannot be printed whole)."""
    return f"{n:,}" if n < 10**18 else f"about 10^{_digits(n) - 1}"


def _digits(n: int) -> int:
    """Decimal digits of ``n > 0`` (its ``str`` may be refused above 4300 digits)."""
    d = int((n.bit_length() - 1) * 0.30102999566398120)  # floor(log10 n) is d or d + 1
    return d + 2 if n >= 10 ** (d + 1) else d + 1


def fewer_values(counts: Iterable[tuple[str, int]]) -> str:
    """``"give fewer values to --yaw (4,000), --z (3)"``: the names of the
    counts above 1, largest first (the advice of a size refusal)."""
    big = sorted(((n, name) for name, n in counts if n > 1), key=lambda c: -c[0])
    return "give fewer values to " + ", ".join(f"{name} ({format_count(n)})" for n, name in big)


#: Parts below 1/SHOWN_PER_CENT of the need are left out of the message.
SHOWN_PER_CENT = 100


def check_fits(
    what: str,
    parts: Mapping[str, int],
    advice: str | Mapping[str, str],
    limit: int | None | Literal["available"] = "available",
) -> int:
    """Refuses a computation that would need more memory than ``limit``.

    Parameters
    ----------
    what : str
        What needs the memory, the message's subject (``"the sweep of
        1,000,000 designs"``).
    parts : mapping of str to int
        Bytes each part will hold at once (``{"designs": ..., "workspace
        axes": ...}``), computed from shapes before anything is allocated;
        their sum is the need. With two parts or more the message lists
        them, largest first (those above 1 % of the need).
    advice : str or mapping of str to str
        What to reduce (the arguments or flags, e.g. ``fewer_values(...)``),
        or that per part: then the advice of the largest parts, largest
        first, joined by "; and ", down to the first part whose smaller
        parts together would fit.
    limit : int, None or "available"
        Bytes available; ``"available"`` (default) is ``available_memory()``,
        None (memory unknown) never refuses.

    Returns
    -------
    int
        The bytes needed (the sum of ``parts``).

    Raises
    ------
    MemoryError
        ``"{what} needs about N GB (part N GB, ...), more than the N GB of
        memory available: {advice}"``.
    """
    need = sum(int(b) for b in parts.values())
    room = available_memory() if isinstance(limit, str) else limit
    if room is None or need <= room:
        return need
    order = sorted((name for name in parts if parts[name] > 0), key=lambda k: -parts[k])
    shown = [k for k in order if parts[k] * SHOWN_PER_CENT >= need]
    detail = ""
    if len(shown) > 1:
        detail = " (" + ", ".join(f"{k} {format_gb(parts[k])}" for k in shown) + ")"
    if not isinstance(advice, str):
        advised: list[str] = []
        rest = need
        for k in order:
            if advised and rest <= room:
                break
            advised.append(k)
            rest -= parts[k]
        advice = "; and ".join(dict.fromkeys(advice[k] for k in advised if k in advice))
    digits = 3  # more where the need and the room would read the same
    while digits < 9 and format_gb(need, digits) == format_gb(room, digits):
        digits += 1
    raise MemoryError(
        f"{what} needs about {format_gb(need, digits)}{detail}, more than the "
        f"{format_gb(room, digits)} of memory available: {advice}"
    )


def format_size(n: int) -> str:
    """A size for messages: ``"24.27 GB"`` from 0.1 GB up, ``"2.5 MB"`` from
    0.1 MB up, else ``"100 bytes"`` (the binding's MemoryError messages
    print sizes the same way)."""
    if n >= 100_000_000:
        return f"{n / 1e9:.2f} GB"
    if n >= 100_000:
        return f"{n / 1e6:.1f} MB"
    return f"{n} bytes"
