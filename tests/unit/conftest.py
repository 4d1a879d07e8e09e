"""Fixtures of the flexible-rotor tests (``import ross`` takes seconds: one ROSS import and
one of each rotor per session; ROSS is imported only by the tests that ask for them)."""

from __future__ import annotations

import pytest

from .flexible_rotors import import_ross_or_skip, ross_test_rotor


@pytest.fixture(scope="session")
def ross():
    return import_ross_or_skip()


@pytest.fixture(scope="session")
def ross_rotor(ross):
    """The ROSS rotor of ``flexible_rotors.ross_test_rotor``."""
    return ross_test_rotor(ross)


@pytest.fixture(scope="session")
def ross_flex(ross_rotor):
    """rebdyn's FlexibleRotor of ``ross_rotor``."""
    from rebdyn.flexible import from_ross

    return from_ross(ross_rotor)


@pytest.fixture(scope="session")
def segment_flex(ross):
    """A 0.6 m, 50 mm steel shaft with a 32.6 kg disk at the middle, nodes every 0.1 m."""
    from rebdyn.flexible import from_segments

    return from_segments([(0.6, 0.05)], disks=[(3, 32.59, 0.3296, 0.1781)],
                         elements_per_segment=6)


@pytest.fixture(scope="session")
def rolling():
    """The NU205 ECP roller bearing model."""
    from rebdyn.bearings import catalogue
    from rebdyn.bearings.model import build_model

    return build_model(catalogue.get("NU205 ECP"))
