"""The ``casing`` command line: ``casing report``, ``casing dynamics``.

Each subcommand lives in its own module with ``add_parser(subparsers)`` and
``run(args) -> int``; this file only dispatches. Exit status: 0 on success,
2 on bad arguments or bad input files (with a message naming the flag or key).
"""

from __future__ import annotations

import argparse
import importlib
import os
import re
import sys
from collections.abc import Sequence

#: subcommand -> module implementing it
SUBCOMMANDS: dict[str, str] = {
    "info": "casing.cli_info",
    "report": "casing.report.cli",
    "dynamics": "casing.cli_dynamics",
}


class UsageError(Exception):
    """A bad flag value or input file; printed and exit status 2."""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="casing",
        description="Kinematics, manipulability and dynamics of parallel-mechanism machines.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for module in SUBCOMMANDS.values():
        importlib.import_module(module).add_parser(sub)
    return parser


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


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(attach_negative_values(sys.argv[1:] if argv is None else argv))
    module = importlib.import_module(SUBCOMMANDS[args.command])
    try:
        status: int = module.run(args)
    except UsageError as exc:
        print(f"casing {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # `casing info | head`: the reader left; say nothing more.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1
    return status


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
