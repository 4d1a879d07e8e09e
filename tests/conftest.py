"""Shared fixtures; the hypothesis profiles are in tests/hypothesis_profiles.py."""

import math

import numpy as np
import pytest

from . import hypothesis_profiles  # noqa: F401  (registers and loads the profile)


@pytest.fixture(scope="session")
def nu306():
    from rebdyn.bearings import catalogue

    return catalogue.get("NU306 ECJ")


@pytest.fixture(scope="session")
def nu306_model(nu306):
    from rebdyn.bearings import build_model

    return build_model(nu306)


def fd_jacobian(f, u, steps):
    """Central finite-difference Jacobian of f at u with per-direction steps."""
    u = np.asarray(u, dtype=float)
    J = np.zeros((len(f(u)), len(u)))
    for d in range(len(u)):
        e = np.zeros(len(u))
        e[d] = steps[d]
        J[:, d] = (f(u + e) - f(u - e)) / (2 * steps[d])
    return J


ROLLER_ON_Y = math.pi / 2
