"""The ``casing`` command line: ``casing info``, ``casing report``, ``casing dynamics``.

Each subcommand is a module of this package with ``add_parser(subparsers)``
and ``run(args) -> int``; :mod:`casing.cli.app` builds the parser and
dispatches. Shared pieces: :class:`casing.cli.usage.UsageError` (a bad flag
or input file: message and exit status 2), :mod:`casing.cli.argv` (negative
flag values), :mod:`casing.cli.geometry` (``--geometry FILE.toml``).
"""

from __future__ import annotations

from casing.cli.app import build_parser, main

__all__ = ["build_parser", "main"]
