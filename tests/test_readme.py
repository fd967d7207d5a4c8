"""The README's commands and example are the ones CI runs and the ones that work."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text(encoding="utf-8")


def blocks(lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", README, flags=re.S)


def test_exactly_two_setup_commands_and_ci_runs_the_second():
    commands = [b.strip() for b in blocks("sh")]
    assert len(commands) == 2, commands
    assert all("\n" not in c for c in commands)
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8").splitlines()
    assert commands[1] in ci, "the README's test command must appear verbatim in .ci/run"
    assert "pytest" in commands[1]


def test_python_examples_run():
    examples = blocks("python")
    assert len(examples) >= 2
    for example in examples:
        # Every warning is an error under pytest's settings: the examples
        # (the arm's uses its realisable design) must run without one.
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            exec(compile(example, "README.md", "exec"), {})
