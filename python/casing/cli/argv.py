"""Command-line words before argparse sees them."""

from __future__ import annotations

import re
from collections.abc import Sequence


def attach_negative_values(argv: Sequence[str]) -> list[str]:
    """Joins ``--flag -10:10:41`` into ``--flag=-10:10:41``.

    argparse takes a token that starts with ``-`` for an option unless it is a
    plain negative number, so ``--roll -10:10:41`` would fail; no option name
    starts with a digit or a dot, so such a token after a long flag is its value.
    """
    out: list[str] = []
    for token in argv:
        prev = out[-1] if out else ""
        if (
            re.match(r"-[\d.]", token)
            and prev.startswith("--")
            and "=" not in prev
            and prev != "--"
        ):
            out[-1] = f"{prev}={token}"
        else:
            out.append(token)
    return out
