"""Shared test configuration: the one hypothesis profile registration.

``HYPOTHESIS_PROFILE`` selects the profile, "ci" by default: deterministic
(derandomize), no deadline, the blob printed on failure, too_slow suppressed.
"dev" draws fresh examples each run. Tests set only ``max_examples`` with
``@settings(...)`` and inherit the rest from the loaded profile.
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
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
