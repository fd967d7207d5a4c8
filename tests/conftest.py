"""Shared test configuration: the one place hypothesis profiles are registered.

``HYPOTHESIS_PROFILE`` selects the profile, "ci" by default: deterministic
(derandomize), no deadline, the blob printed on failure, too_slow suppressed.
"dev" draws fresh examples each run. Tests set only ``max_examples`` with
``@settings(...)`` and inherit the rest from the loaded profile.

"fuzz-long" is the long run of the fuzz suite (``HYPOTHESIS_PROFILE=fuzz-long
python -m pytest tests/fuzz``): fresh examples each run, and 50 times the
examples of each fuzz test (``tests/fuzz/hostile.py: examples`` scales by
this profile's ``max_examples`` / 100).
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

settings.register_profile(
    "ci",
    deadline=None,
    derandomize=True,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile("dev", deadline=None, print_blob=True)
settings.register_profile(
    "fuzz-long",
    max_examples=5000,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
