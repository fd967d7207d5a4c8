"""The ``casing`` command: the parser of every subcommand, and ``main``.

Bare ``casing`` prints the help (exit status 0); ``casing --version`` the
version. Exit status: 0 on success, 2 on bad arguments or bad input files (with a
message naming the flag or key), 130 on Ctrl-C, as each subcommand documents
otherwise.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from types import ModuleType

from casing import _casing
from casing.cli import design, dynamics, info, report
from casing.cli.argv import attach_negative_values
from casing.cli.usage import UsageError

#: subcommand -> module implementing it
SUBCOMMANDS: dict[str, ModuleType] = {
    "info": info,
    "report": report,
    "dynamics": dynamics,
    "design": design,
}


def build_parser() -> argparse.ArgumentParser:
    """The parser of ``casing`` and its subcommands."""
    parser = argparse.ArgumentParser(
        prog="casing",
        description="Kinematics, manipulability and dynamics of parallel-mechanism machines.",
    )
    parser.add_argument("--version", action="version", version=f"casing {_casing.__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for module in SUBCOMMANDS.values():
        module.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Runs ``casing`` with ``argv`` (default ``sys.argv[1:]``); returns the exit status."""
    parser = build_parser()
    words = sys.argv[1:] if argv is None else argv
    if not words:
        # bare `casing`: the help, on stdout, and success
        parser.print_help()
        return 0
    args = parser.parse_args(attach_negative_values(words))
    try:
        status: int = SUBCOMMANDS[args.command].run(args)
    except UsageError as exc:
        print(f"casing {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"casing {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # `casing info | head`: the reader left; say nothing more.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1
    return status


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
