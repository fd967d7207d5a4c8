"""``--geometry FILE.toml``, shared by the oscillator's subcommands."""

from __future__ import annotations

from casing.cli.usage import UsageError
from casing.geometry import Geometry

#: Help text of ``--geometry``.
GEOMETRY_HELP = "geometry file (default: the default geometry of docs/model.md)"


def load_geometry(path: str | None) -> Geometry:
    """The geometry of ``--geometry``, or the default; bad files are usage errors."""
    if path is None:
        return Geometry.default()
    try:
        return Geometry.from_file(path)
    except (OSError, ValueError, TypeError) as exc:
        raise UsageError(f"--geometry: {exc}") from None
