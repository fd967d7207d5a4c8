"""Where a report's slice comes from, in words (``report.slices.sources_text``),
as its docstring and ``summary.md`` say it (found by mutation testing,
docs/testing.md)."""

from __future__ import annotations

from casing.report.slices import sources_text


def test_every_axis_at_its_middle_is_said_once():
    assert sources_text({}) == "the middle of each axis"
    every = {n: "middle" for n in ("z", "roll", "pitch", "yaw")}
    assert sources_text(every) == "the middle of each axis"


def test_the_sources_by_kind():
    # the docstring's example
    assert sources_text({"z": "at"}) == (
        "z as given (--at); roll, pitch, yaw at the middle of their axes"
    )
