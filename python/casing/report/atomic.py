"""A report folder is whole or untouched: staging, the commit, and Ctrl-C.

``write_report`` writes every file into a staging folder inside ``out``
(``out/.partial-<pid>-<random>/``, so on the same file system), then
commits: it removes the previous report's ``summary.json``, moves each new
file into ``out`` with ``os.replace`` (atomic per file) and moves
``summary.json`` last. ``summary.json`` is the marker of a whole report: a
folder that has it holds the report it describes, one without it holds no
report. Files in ``out`` that are not a report's are left alone; the files
of an earlier report are replaced.

SIGINT and SIGTERM are held while the moves run (a few milliseconds) and
delivered when they are done, so Ctrl-C never splits a commit. The commit
holds an exclusive ``flock`` on ``out``: two reports written into one folder
at once commit one after the other (the last one wins, whole). On an error
or an interrupt before the commit the staging folder is removed, and so is
``out`` if it was created for the report and is still empty: the folder is
as it was. Only a process killed outright (SIGKILL, a power cut) can leave a
staging folder behind; it is no report, and can be deleted.

Writing NetCDF through xarray must not be interrupted by an exception:
xarray's file lock can be left held by a ``KeyboardInterrupt`` and the
clean-up then waits for it forever. :func:`signals_held` with
``only_if_raising=True`` holds a Ctrl-C that would raise there and raises it
once the file is written; a handler that does not raise (``casing report``
exits at once, see :func:`discard_all`) is left in place.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import tempfile
import threading
from collections.abc import Iterator, Sequence
from pathlib import Path
from types import ModuleType, TracebackType
from typing import Any

fcntl: ModuleType | None
try:
    import fcntl
except ImportError:  # pragma: no cover - not on POSIX
    fcntl = None

#: The stagings of reports being written by this process (see ``discard_all``).
_ACTIVE: set[Staging] = set()

#: The prefix of a staging folder's name.
PARTIAL_PREFIX = ".partial-"


class Staging:
    """A staging folder inside ``out``, removed unless committed.

    Use as a context manager: ``with Staging(out) as stage:`` write into
    ``stage.path``, then ``stage.commit(names, marker)``.

    Parameters
    ----------
    out : Path
        The report folder; created (with its parents) if missing.
    """

    def __init__(self, out: Path) -> None:
        self.out = out
        self.created = False
        self.committed = False
        self.path = out  # set by __enter__

    def __enter__(self) -> Staging:
        self.created = not self.out.exists()
        self.out.mkdir(parents=True, exist_ok=True)
        self.path = Path(tempfile.mkdtemp(prefix=f"{PARTIAL_PREFIX}{os.getpid()}-", dir=self.out))
        _ACTIVE.add(self)
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if not self.committed:
            self.discard()

    def discard(self) -> None:
        """Removes the staging folder, and ``out`` if it was created for it and is empty."""
        _ACTIVE.discard(self)
        shutil.rmtree(self.path, ignore_errors=True)
        if self.created:
            with contextlib.suppress(OSError):
                self.out.rmdir()  # only if empty

    def commit(self, names: Sequence[str], marker: str) -> None:
        """Moves the files ``names`` from the staging folder into ``out``,
        ``marker`` (one of them) last, with SIGINT and SIGTERM held and
        ``out`` locked (see the module docs).

        Raises
        ------
        IsADirectoryError
            A name is taken by a folder in ``out``; nothing was moved.
        OSError
            A move failed; ``out`` then holds no ``marker`` (no report).
        """
        for name in names:
            target = self.out / name
            if target.is_dir() and not target.is_symlink():
                raise IsADirectoryError(f"{target} is a folder; a report file goes there")
        with signals_held(), _locked(self.out):
            (self.out / marker).unlink(missing_ok=True)
            for name in [n for n in names if n != marker] + [marker]:
                os.replace(self.path / name, self.out / name)
            self.path.rmdir()
            _ACTIVE.discard(self)
            self.committed = True


@contextlib.contextmanager
def _locked(folder: Path) -> Iterator[None]:
    """An exclusive ``flock`` on ``folder`` (where the platform has one), so
    that two reports committed into one folder at once commit one after the
    other."""
    if fcntl is None:  # pragma: no cover - not on POSIX
        yield
        return
    fd = os.open(folder, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)  # releases the lock


def discard_all() -> None:
    """Discards every staging of this process that is not committed.

    For a signal handler that ends the process at once (``os._exit``), as
    ``casing report``'s does: it leaves each ``out`` as it was.
    """
    for stage in list(_ACTIVE):
        stage.discard()


#: The signals held during a commit.
HELD_SIGNALS: tuple[int, ...] = (signal.SIGINT, signal.SIGTERM)


@contextlib.contextmanager
def signals_held(
    signums: tuple[int, ...] = HELD_SIGNALS, *, only_if_raising: bool = False
) -> Iterator[None]:
    """Holds the signals ``signums`` while the block runs and delivers them
    afterwards.

    Parameters
    ----------
    signums : tuple of int
        Default SIGINT and SIGTERM.
    only_if_raising : bool
        Hold a signal only while its handler is Python's default SIGINT
        handler (which raises ``KeyboardInterrupt``); leave others alone.

    Notes
    -----
    Signal handlers run in the main thread, so in another thread this does
    nothing. A signal caught in the block is raised again with
    ``signal.raise_signal`` once the previous handlers are back.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    saved: dict[int, Any] = {}
    caught: list[int] = []
    for signum in signums:
        previous = signal.getsignal(signum)
        if previous is None or (only_if_raising and previous is not signal.default_int_handler):
            continue
        saved[signum] = previous
        signal.signal(signum, lambda got, frame: caught.append(got))
    try:
        yield
    finally:
        for signum, previous in saved.items():
            signal.signal(signum, previous)
        for signum in dict.fromkeys(caught):
            signal.raise_signal(signum)
