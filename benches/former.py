"""A module of the package as it was at an earlier commit, for timing a
former implementation against the current one in one run (not a test).

``former("python/casing/mechanism/guide.py")`` runs that file's source at
commit ``FORMER`` (the last with the best guide search and forward
kinematics of a Mechanism in Python) as a module of its own, importing
today's ``casing`` for everything it uses.
"""

from __future__ import annotations

import subprocess
import sys
import types
from pathlib import Path

#: The commit before the native best guide search and forward kinematics.
FORMER = "98de5ad"
ROOT = Path(__file__).resolve().parents[1]


def former(path: str, rev: str = FORMER) -> types.ModuleType:
    """The module at ``path`` (relative to the repository) as of ``rev``."""
    source = subprocess.run(
        ["git", "show", f"{rev}:{path}"], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout
    name = f"former_{Path(path).stem}"
    module = types.ModuleType(name)
    sys.modules[name] = module
    exec(compile(source, f"{rev}:{path}", "exec"), module.__dict__)
    return module
