"""The usage error of every subcommand."""

from __future__ import annotations


class UsageError(Exception):
    """A bad flag value or input file: printed as ``casing CMD: error: ...``,
    exit status 2. The message names the flag or the file's key."""
