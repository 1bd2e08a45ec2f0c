"""Shared pytest configuration: hypothesis profiles.

``ci`` (selected when the environment variable ``CI`` is ``true``) runs fewer examples,
derandomised and without deadlines, so the suite is reproducible and fits the CI budget;
``dev`` (the default) explores more; ``stress`` is for hunting bugs by hand.
``HYPOTHESIS_PROFILE`` overrides the choice.
"""

import os

from hypothesis import HealthCheck, settings

settings.register_profile(
    "ci",
    max_examples=25,
    deadline=None,
    derandomize=True,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile(
    "dev",
    max_examples=60,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)

settings.register_profile(
    "stress",
    max_examples=600,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)

_default = "ci" if os.environ.get("CI", "").lower() == "true" else "dev"
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", _default))
