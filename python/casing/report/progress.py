"""A plain-text progress bar for ``manipulability_grid(progress=...)``.

It stays silent for grids that finish in under about a second: it first
draws once the elapsed time, or the time projected from the poses done so
far, reaches ``after`` seconds. On a terminal it redraws one line in place;
on anything else (a log file, a pipe) it writes the final line only.

Why not tqdm: its ``delay=`` waits on the elapsed time only, so a grid
projected to take a minute still shows nothing for its first second, where
this bar shows at the first slab; on a stream that is not a terminal tqdm
writes every refresh (``\r`` frames) into the log, where this bar writes one
line; and it would be one more dependency of the report for some sixty
lines whose behaviour the tests pin down.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import TextIO


class ProgressBar:
    """Callable as ``progress(done, total)``; call ``close()`` when the grid is done.

    Parameters
    ----------
    stream : text stream, optional
        Where to draw (default ``sys.stderr``).
    label : str
        Shown before the bar.
    unit : str
        What ``done`` and ``total`` count (default ``"poses"``).
    after : float
        Seconds a grid must take (or be projected to take) before the bar shows.
    width : int
        Characters of the bar itself.
    redraw : bool, optional
        Redraw in place with ``\\r`` (default: if ``stream`` is a terminal).
    clock : callable, optional
        Seconds, monotonic (default ``time.monotonic``); for tests.
    """

    def __init__(
        self,
        stream: TextIO | None = None,
        *,
        label: str = "grid",
        unit: str = "poses",
        after: float = 1.0,
        width: int = 30,
        redraw: bool | None = None,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.stream = sys.stderr if stream is None else stream
        self.label = label
        self.unit = unit
        self.after = after
        self.width = width
        self.redraw = self.stream.isatty() if redraw is None else redraw
        self.clock = clock
        self.start = clock()
        self.shown = False
        self.closed = False
        self._line = ""

    def line(self, done: int, total: int, elapsed: float) -> str:
        """The bar's text for ``done`` of ``total`` (poses, or ``unit``) after ``elapsed`` s."""
        frac = done / total if total else 1.0
        fill = round(frac * self.width)
        bar = "#" * fill + "." * (self.width - fill)
        return f"{self.label} [{bar}] {frac:4.0%} {done:,}/{total:,} {self.unit} {elapsed:.1f} s"

    def __call__(self, done: int, total: int) -> None:
        elapsed = self.clock() - self.start
        projected = elapsed * total / done if done else 0.0
        if not self.shown and max(elapsed, projected) < self.after:
            return
        if self.closed:
            return
        self.shown = True
        self._line = self.line(done, total, elapsed)
        if self.redraw:
            self.stream.write("\r" + self._line)
            self.stream.flush()
        if done >= total:
            self.close()

    def close(self) -> None:
        """Ends the bar's line (writing its last state if not redrawing); idempotent.

        Called by the bar itself when ``done == total``.
        """
        if not self.shown or self.closed:
            return
        self.closed = True
        self.stream.write(("" if self.redraw else self._line) + "\n")
        self.stream.flush()
