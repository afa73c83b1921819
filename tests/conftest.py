"""Shared test settings.

Hypothesis: no per-example deadline and no "too slow" health check. CI machines are
shared and small (2 cores); a property must hold, however long one example takes on a
loaded machine. Speed is measured in benchmarks/, never by timed unit tests.
"""

from __future__ import annotations

from hypothesis import HealthCheck, settings

settings.register_profile(
    "acdm", deadline=None, suppress_health_check=[HealthCheck.too_slow],
    print_blob=True)
settings.load_profile("acdm")
