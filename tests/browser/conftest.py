"""A headless Chromium for the page tests, from the system's packages.

The driver is the system's ``chromedriver`` (Debian's ``chromium-driver``),
given by path, so Selenium downloads nothing (its manager is never run).
Without Chromium the tests fail when ``CI`` is set and are skipped
otherwise. Screenshots go to ``$CASING_ARTIFACTS`` (default
``target/ci-artifacts/`` of the checkout, not committed).
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Iterator
from typing import Any

import pytest

CHROMEDRIVER = os.environ.get("CASING_CHROMEDRIVER", "/usr/bin/chromedriver")
CHROMIUM = os.environ.get("CASING_CHROMIUM", "/usr/bin/chromium")


def _missing() -> str | None:
    for path in (CHROMIUM, CHROMEDRIVER):
        if shutil.which(path) is None:
            return f"{path} not found (apt-get install chromium chromium-driver)"
    try:
        import selenium  # noqa: F401
    except ImportError:
        return "selenium is not installed (pip install 'casing[test]')"
    return None


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    """One headless Chromium for the module's tests, logging the console and
    the network."""
    reason = _missing()
    if reason is not None:
        if os.environ.get("CI"):
            pytest.fail(f"the browser tests need Chromium in CI: {reason}")
        pytest.skip(reason)
    pytest.importorskip("bokeh")
    # The driver is given by path, so Selenium Manager is not needed; offline,
    # it could not download anything even if it ran.
    os.environ["SE_OFFLINE"] = "true"
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for arg in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-dev-shm-usage",
        "--window-size=1300,1400",
        "--hide-scrollbars",
    ):
        opts.add_argument(arg)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    driver = webdriver.Chrome(service=Service(executable_path=CHROMEDRIVER), options=opts)
    driver.set_page_load_timeout(60)
    try:
        yield driver
    finally:
        driver.quit()
