"""``--geometry FILE.toml``, shared by the subcommands."""

from __future__ import annotations

import re

from casing.cli.usage import UsageError
from casing.geometry import Geometry
from casing.loading import load
from casing.mechanism import Mechanism

#: Help text of ``--geometry``.
GEOMETRY_HELP = (
    'geometry file: an oscillator\'s, or a machine file of any kind (kind = "stewart", '
    '"rps3", ...) (default: the default geometry of docs/model.md)'
)

#: The task coordinates any machine may have, in the order the flags are listed.
TASK_COORDINATES = ("x", "y", "z", "roll", "pitch", "yaw")


def load_geometry(path: str | None) -> Geometry:
    """The geometry of ``--geometry``, or the default; bad files are usage errors."""
    if path is None:
        return Geometry.default()
    try:
        return Geometry.from_file(path)
    except (OSError, ValueError, TypeError) as exc:
        raise UsageError(f"--geometry: {exc}") from None


def load_machine(path: str | None) -> Geometry | Mechanism:
    """The oscillator's geometry or the machine of ``--geometry`` (any kind,
    ``casing.load``), or the default geometry; bad files are usage errors."""
    if path is None:
        return Geometry.default()
    try:
        return Geometry.from_file(path)
    except (OSError, ValueError, TypeError) as exc:
        first = exc
    if not _names_a_kind(path):
        raise UsageError(f"--geometry: {first}") from None
    try:
        return load(path)
    except (OSError, ValueError, TypeError) as exc:
        raise UsageError(f"--geometry: {exc}") from None


def _names_a_kind(path: str) -> bool:
    """The file looks like a mechanism file (a ``kind`` line or ``[[leg]]``
    tables): its own reader's message is then the one to show."""
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read(1 << 20)
    except OSError:
        return False
    return re.search(r"^\s*(kind\s*=|\[\[leg\]\])", text, re.MULTILINE) is not None


def axis_unit(name: str) -> str:
    """The command line's unit of a task axis: degrees for an angle, else m."""
    return "deg" if name in ("roll", "pitch", "yaw") else "m"
