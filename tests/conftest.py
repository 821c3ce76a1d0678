"""Hypothesis profiles of the suite and of the campaign.

`suite` (the default, used by `python -m pytest` and CI): derandomized, so every run draws
the same examples as the last one; no deadline (a slow machine is not a failure); no
example database (nothing a previous run left behind changes what runs); the falsifying
example is printed in full. `campaign` (`python -m tests.campaign`): random seeds, the same
checks, failures shrunk and reported for keeping as regression examples. The environment
variable `BTVERIFY_HYPOTHESIS_PROFILE` selects one; pytest's `--hypothesis-profile` too.
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

PROFILE_VARIABLE = "BTVERIFY_HYPOTHESIS_PROFILE"

settings.register_profile(
    "suite", derandomize=True, deadline=None, database=None, print_blob=True,
    suppress_health_check=[HealthCheck.too_slow])
settings.register_profile(
    "campaign", derandomize=False, deadline=None, database=None, print_blob=True,
    suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get(PROFILE_VARIABLE, "suite"))
