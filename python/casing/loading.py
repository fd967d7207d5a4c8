"""``casing.load``: one reader for every machine file.

A file with a ``kind`` key and ``[[leg]]`` tables is a mechanism file
(:mod:`casing.mechanism.model`), read as a :class:`casing.Mechanism`; a
file of ``[[actuator]]`` tables (today's oscillator files, with or without
``kind = "casing-oscillator"``) is read as a :class:`casing.Geometry`, the
oscillator with every feature of its own functions.
"""

from __future__ import annotations

import os

from casing._arrays import parse_toml
from casing.geometry import Geometry, read_text_file
from casing.mechanism.model import Mechanism, from_mapping


def load(path: str | os.PathLike[str]) -> Geometry | Mechanism:
    """Reads a machine file.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    Geometry or Mechanism
        A ``Geometry`` for an oscillator file of ``[[actuator]]`` tables, a
        ``Mechanism`` for a file of ``kind`` and ``[[leg]]`` tables.

    Raises
    ------
    ValueError
        The file is too large, not UTF-8, not TOML, or a key is missing or
        wrong (the message names the file and the key).
    TypeError
        ``path`` not a path.
    OSError
        The file cannot be read.
    """
    p, text = read_text_file(path, "machine file")
    doc = parse_toml(text, str(p))
    if "leg" in doc or doc.get("kind", "casing-oscillator") != "casing-oscillator":
        return from_mapping(doc, str(p))
    doc.pop("kind", None)
    if "actuator" not in doc and "l5" not in doc:
        return from_mapping({"kind": "casing-oscillator", **doc}, str(p))
    return Geometry.from_toml(_without_kind(text), source=str(p))


def _without_kind(text: str) -> str:
    """The text without its top-level ``kind = "casing-oscillator"`` line
    (the oscillator's own reader knows no ``kind`` key)."""
    lines = text.splitlines()
    out = []
    in_table = False
    for line in lines:
        s = line.strip()
        if s.startswith("["):
            in_table = True
        if not in_table and s.replace(" ", "").startswith("kind="):
            continue
        out.append(line)
    return "\n".join(out) + "\n"
