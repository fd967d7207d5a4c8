"""The fuzz suite's report: how often each entry point gave each outcome.

Printed at the end of a run that collected fuzz tests (``python -m pytest
tests/fuzz``; the profiles are in ``tests/conftest.py``).
"""

from __future__ import annotations

from typing import Any

from hostile import OUTCOMES


def pytest_terminal_summary(terminalreporter: Any) -> None:
    if not OUTCOMES:
        return
    terminalreporter.section("fuzz outcomes (entry point: outcome count, ...)")
    total = 0
    for entry in sorted(OUTCOMES):
        counts = OUTCOMES[entry]
        total += sum(n for k, n in counts.items() if not k.startswith("warned"))
        text = ", ".join(f"{k} {n}" for k, n in counts.most_common())
        terminalreporter.write_line(f"{entry}: {text}")
    terminalreporter.write_line(f"{total} calls")
