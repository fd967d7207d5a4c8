"""The ``casing`` command line: ``casing report``, ``casing dynamics``.

Each subcommand lives in its own module with ``add_parser(subparsers)`` and
``run(args) -> int``; this file only dispatches. Exit status: 0 on success,
2 on bad arguments or bad input files (with a message naming the flag or key).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

#: subcommand -> module implementing it
SUBCOMMANDS: dict[str, str] = {
    "info": "casing.cli_info",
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


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    module = importlib.import_module(SUBCOMMANDS[args.command])
    try:
        status: int = module.run(args)
    except UsageError as exc:
        print(f"casing {args.command}: error: {exc}", file=sys.stderr)
        return 2
    return status


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
