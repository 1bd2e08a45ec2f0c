"""Shared fixtures and hypothesis profiles for the igpath test suite.

Profiles: ``ci`` (fewer examples, derandomised, no deadline) is selected when the
environment variable ``CI`` is ``true``; ``dev`` (alias ``default``) otherwise; ``stress``
is for hunting bugs by hand. ``IGPATH_HYPOTHESIS_PROFILE`` (or ``HYPOTHESIS_PROFILE``)
names one explicitly. Tests that set ``max_examples`` themselves keep their own count.
"""

import os

import matplotlib
from hypothesis import HealthCheck, settings

matplotlib.use("Agg")

_COMMON = {"deadline": None, "print_blob": True, "suppress_health_check": [HealthCheck.too_slow]}
settings.register_profile("ci", max_examples=25, derandomize=True, **_COMMON)
settings.register_profile("dev", max_examples=60, **_COMMON)
settings.register_profile("default", max_examples=60, **_COMMON)
settings.register_profile("stress", max_examples=600, **_COMMON)

_chosen = os.environ.get("IGPATH_HYPOTHESIS_PROFILE") or os.environ.get("HYPOTHESIS_PROFILE")
if not _chosen:
    _chosen = "ci" if os.environ.get("CI", "").lower() == "true" else "dev"
settings.load_profile(_chosen)
