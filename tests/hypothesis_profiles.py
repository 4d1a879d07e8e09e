"""The suite's two hypothesis profiles (docs/index.md, "Tests").

- ``ci`` (the default, ``make test`` and CI): **derandomized**. The examples are a
  fixed function of each test's source, so the same tree gives the same verdict on
  every run and every machine; no example database is read or written.
- ``thorough`` (``make test-thorough``, ``HYPOTHESIS_PROFILE=thorough``): randomized,
  with :data:`THOROUGH_FACTOR` times each test's examples (600 where a test sets none).
  Run it before a change lands; every counterexample it finds becomes an ``@example``
  or a regular test, so that the ``ci`` profile keeps it.

A test that sets its own count writes ``@settings(max_examples=examples(40))``: 40
under ``ci``, 400 under ``thorough``.
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

#: how many times more examples ``thorough`` draws than ``ci`` for a test that sets its own
THOROUGH_FACTOR = 10

settings.register_profile(
    "ci", max_examples=40, deadline=None, derandomize=True, database=None,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile(
    "thorough", max_examples=600, deadline=None, derandomize=False, print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
PROFILE = os.environ.get("HYPOTHESIS_PROFILE", "ci")
if PROFILE not in ("ci", "thorough"):
    raise RuntimeError(f"HYPOTHESIS_PROFILE = {PROFILE!r} is unknown: use 'ci' or 'thorough'")
settings.load_profile(PROFILE)


def examples(n: int) -> int:
    """A test's example count under the loaded profile: ``n`` for ``ci``,
    ``THOROUGH_FACTOR * n`` for ``thorough``."""
    return n * THOROUGH_FACTOR if PROFILE == "thorough" else n
