"""pytest configuration shared by the whole suite.

Owns the Hypothesis profiles and the custom markers:

* profile "ci" (default): deterministic (derandomize=True), about 60 examples per test, no
  deadline, failing examples printed as reproducible blobs;
* profile "fuzz": 2000 examples per test, random seeds; select it with
  ``HYPOTHESIS_PROFILE=fuzz pytest``;
* marker ``sanitizer_subset``: the small, fast subset CI runs against the ASan/UBSan build
  (``pytest -m sanitizer_subset``).
"""

from __future__ import annotations

import os

import pytest
from hypothesis import HealthCheck, settings

settings.register_profile(
    "ci",
    derandomize=True,
    max_examples=60,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile(
    "fuzz",
    max_examples=2000,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers",
        "sanitizer_subset: small fast subset run under the ASan/UBSan build in CI",
    )
