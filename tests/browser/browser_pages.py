"""Helpers of the page tests: open a page, wait, read the Bokeh models and the DOM."""

from __future__ import annotations

import json
import os
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]

#: Finds elements by CSS selector through every shadow root (Bokeh 3 draws
#: its widgets inside them).
DEEP = """
function deep(root, sel, out) {
  root.querySelectorAll(sel).forEach((e) => out.push(e));
  root.querySelectorAll("*").forEach((e) => { if (e.shadowRoot) deep(e.shadowRoot, sel, out); });
  return out;
}
"""


def artifacts() -> Path:
    """The folder for screenshots (created): ``$CASING_ARTIFACTS``, default
    ``target/ci-artifacts/`` of the checkout (not committed)."""
    out = Path(os.environ.get("CASING_ARTIFACTS", ROOT / "target" / "ci-artifacts"))
    out.mkdir(parents=True, exist_ok=True)
    return out


def open_page(driver: Any, path: Path, timeout: float = 40.0) -> None:
    """Loads ``path`` from ``file://`` and waits until the maps are drawn."""
    driver.get_log("browser")  # forget what earlier pages logged
    driver.get_log("performance")
    driver.get(path.resolve().as_uri())
    script = "return !!(window.__casing_explore && window.__casing_explore.X >= 0)"
    wait(driver, script, timeout=timeout)


def wait(driver: Any, script: str, *args: Any, timeout: float = 20.0) -> Any:
    """Runs ``script`` (with ``args``) until it returns something true; returns that."""
    end = time.monotonic() + timeout
    while True:
        got = driver.execute_script(script, *args)
        if got:
            return got
        if time.monotonic() > end:
            raise AssertionError(f"timed out waiting for: {script}")
        time.sleep(0.05)


def model(driver: Any, name: str, attr: str) -> Any:
    """An attribute of the Bokeh model named ``name``."""
    return driver.execute_script(
        "return Bokeh.documents[0].get_model_by_name(arguments[0])[arguments[1]];", name, attr
    )


def set_model(driver: Any, name: str, attr: str, value: Any) -> None:
    """Sets an attribute of a Bokeh model, as its widget does when used."""
    driver.execute_script(
        "Bokeh.documents[0].get_model_by_name(arguments[0])[arguments[1]] = arguments[2];",
        name,
        attr,
        value,
    )


def map_data(driver: Any, panel: int = 0, source: str = "map") -> dict[str, list[Any]]:
    """A source of a panel (``map``: every cell; ``hatch``, ``singular``: the
    overlays' cells): its columns as lists (NaN as None)."""
    return driver.execute_script(
        """
        const name = "casing-" + arguments[1] + "-" + arguments[0];
        const d = Bokeh.documents[0].get_model_by_name(name).data;
        const out = {};
        for (const k of Object.keys(d)) {
          const bad = (v) => typeof v === "number" && !Number.isFinite(v);
          out[k] = Array.from(d[k], (v) => (bad(v) ? null : v));
        }
        return out;
        """,
        panel,
        source,
    )


def readout(driver: Any) -> dict[str, Any]:
    """The readout: the pose's grid index, its text, and each panel's value."""
    return driver.execute_script(
        """
        const el = document.getElementById("casing-readout");
        return {
          index: JSON.parse(el.dataset.index), field: el.dataset.field,
          pose: el.querySelector(".pose").textContent,
          values: Array.from(el.querySelectorAll(".value"), (e) => e.dataset.value),
          texts: Array.from(el.querySelectorAll(".value"), (e) => e.textContent),
        };
        """
    )


def problems(driver: Any) -> tuple[list[Any], list[str]]:
    """The console's warnings and errors, and every network request that is
    not ``file:`` or ``data:``, since the page was opened."""
    logs = [e for e in driver.get_log("browser") if e["level"] in ("WARNING", "SEVERE")]
    requests = []
    for entry in driver.get_log("performance"):
        msg = json.loads(entry["message"])["message"]
        if msg["method"] == "Network.requestWillBeSent":
            url = msg["params"]["request"]["url"]
            if not url.startswith(("file:", "data:")):
                requests.append(url)
    resources = driver.execute_script(
        "return performance.getEntriesByType('resource').map((e) => e.name);"
    )
    requests += [u for u in resources if not u.startswith(("file:", "data:"))]
    return logs, requests
